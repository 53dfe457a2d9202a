"""The element registry: every coupling type is an Element with its own compile_into(), the nl
dispatch is built from NL_TYPES alone, and the compiled rows of each family agree in length."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest
from numba import njit

from transmission_sim.model.compile import CompiledModel, Rows
from transmission_sim.model.elements import COUPLING_TYPES, ELEMENT_TYPES, NL_TYPES
from transmission_sim.model.elements.base import Element, NlElement
from transmission_sim.model.elements.nl_dispatch import _chain, nl_torque
from transmission_sim.model.schema import model_from_dict


def test_every_type_is_an_element_that_compiles_itself():
    assert set(ELEMENT_TYPES.values()) == set(COUPLING_TYPES)
    for cls in COUPLING_TYPES:
        assert issubclass(cls, Element), cls
        assert cls.compile_into is not Element.compile_into, f"{cls.__name__} has no compile_into()"
    for cls in NL_TYPES:
        assert issubclass(cls, NlElement) and callable(cls.LAW), cls
    ids = [cls.KERNEL_ID for cls in NL_TYPES]
    assert len(set(ids)) == len(ids)


def test_unregistered_nl_kind_is_nan():
    t, loss = nl_torque(max(c.KERNEL_ID for c in NL_TYPES) + 1, 0.1, 2.0, 1.0, np.zeros(4), np.zeros(4))
    assert math.isnan(t) and math.isnan(loss)


@njit(cache=False)
def _cubic_law(d, wa, wb, p, u):  # noqa: ARG001
    return p[0] * d**3, 0.0


@dataclass(frozen=True)
class _Cubic(NlElement):
    TYPE: ClassVar[str] = "test_cubic"
    KERNEL_ID: ClassVar[int] = 41
    name: str
    body_a: str
    body_b: str
    k3: float

    def kernel_row(self) -> tuple[float, ...]:
        return (self.k3,)

    def linear_twist_rad(self) -> float:
        return 0.05


_Cubic.LAW = staticmethod(_cubic_law)


def test_a_new_nl_type_needs_only_its_registry_entry():
    """The dispatch built from a registry that holds one more type calls that type's law, the others'
    still; nothing else is written for it."""
    chain = _chain((*NL_TYPES, _Cubic))
    p = np.array([2.0e4, 0.0, 0.0])
    assert chain(41, 0.1, 0.0, 0.0, p, np.zeros(4))[0] == pytest.approx(2.0e4 * 0.1**3, rel=1e-15)
    cls = NL_TYPES[0]
    q = np.zeros(64)
    assert chain(cls.KERNEL_ID, 0.0, 1.0, 0.0, q, np.zeros(4)) == nl_torque(cls.KERNEL_ID, 0.0, 1.0, 0.0, q, np.zeros(4))
    # its linearisation comes from the same law: dT/dd = 3 k3 d0^2 at d0 = 0.05 rad, no damping
    (term,) = _Cubic("c", "a", "b", 2.0e4).linear_terms()
    assert term.stiffness == pytest.approx(3 * 2.0e4 * 0.05**2, rel=1e-6) and term.damping == 0.0
    assert term.coefficients == (("a", 1.0), ("b", -1.0))


def _two_body(couplings):
    return model_from_dict({"name": "t", "bodies": [{"name": "a", "inertia_kg_m2": 0.1}, {"name": "b", "inertia_kg_m2": 0.2}],
                            "couplings": couplings})  # fmt: skip


def test_rows_keep_each_family_aligned():
    model = _two_body([{"name": "s", "type": "shaft", "body_a": "a", "body_b": "b", "stiffness_nm_rad": 100.0},
                       {"name": "d", "type": "drag", "body": "b", "coefficient_nms_rad": 0.5}])  # fmt: skip
    rows = Rows(model, None, None)
    assert rows.add(shaft_body=(0, 1), shaft_par=(1.0, 2.0)) == 0
    assert rows.add(shaft_body=(1, 0), shaft_par=(3.0, 4.0)) == 1
    out = rows.arrays()
    assert out["shaft_par"].shape == (2, 2) and not out["shaft_par"].flags.writeable
    rows.add(shaft_body=(0, 1))  # a shaft row without its parameters
    with pytest.raises(AssertionError, match="shaft"):
        rows.arrays()
    assert {f for f in CompiledModel.__dataclass_fields__} >= set(out)


def test_a_type_without_compile_into_or_kernel_row_cannot_be_built():
    @dataclass(frozen=True)
    class NoRows(Element):
        name: str

    @dataclass(frozen=True)
    class NoKernelRow(NlElement):
        name: str
        body_a: str
        body_b: str

    with pytest.raises(TypeError, match="compile_into"):
        NoRows("x")
    with pytest.raises(TypeError, match="kernel_row"):
        NoKernelRow("x", "a", "b")
