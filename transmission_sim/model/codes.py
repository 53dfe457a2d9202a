"""Named integer codes shared by Python and the numba kernels, defined once.

numba reads module-level integers as compile-time constants, so ``kernel.py`` compares against
these names and compiles to the same code as with literals.
"""

from __future__ import annotations

__all__ = [
    "BODY_A", "BODY_B", "EVENT_NAMES", "FRICTION_LOCKED", "KIND_NAMES", "N_EVENT_COUNTS", "SYNC_PHASE_NAMES",
]  # fmt: skip

# CompiledModel.coupling_kind: which family's arrays hold a coupling (coupling_local = its row there)
KIND_SHAFT = 0
KIND_CLUTCH = 1        # clutch damper (004 eq. 9-12)
KIND_MESH = 2
KIND_DRAG = 3
KIND_RELDRAG = 4
KIND_LOAD = 5          # load_torque and viscous_load
KIND_NL = 6            # speed/angle couplings of elements/nl_dispatch.py
KIND_BACKLASH = 7      # torsional backlash
KIND_FRICTION = 8      # friction clutch / brake
KIND_SYNC = 9          # synchronizer: one friction row (cone) + one backlash row (dogs)
KIND_PLANETARY = 10    # planetary set: pl_range rows of the mesh arrays
KIND_NAMES = ("shaft", "clutch_damper", "gear_mesh", "drag", "relative_drag", "load", "nl",
              "torsional_backlash", "friction_clutch", "synchronizer", "planetary_set")  # fmt: skip

# columns of every two-body ``*_body`` array (a ground end is body -1)
BODY_A = 0
BODY_B = 1

# mode switches located inside a substep (kernel._find_event), index into Simulator.event_counts
EVENT_MESH_CONTACT = 0
EVENT_CLUTCH_STAGE = 1
EVENT_CLUTCH_DIRECTION = 2
EVENT_BACKLASH_CONTACT = 3     # torsional backlash or dog teeth
EVENT_SLIP_ZERO = 4            # friction slip reaches zero: lock (or a cone releases its sleeve)
EVENT_BREAK_AWAY = 5           # locked friction row exceeds its capacity
EVENT_MAX_EVENTS = 6           # not a switch: substeps that hit MAX_EVENTS
N_EVENT_COUNTS = 7
EVENT_NAMES = ("mesh_contact", "clutch_stage", "clutch_direction", "backlash_contact", "slip_zero",
               "break_away", "max_events")  # fmt: skip

# friction row mode (Modes.fc_mode): 0 locked, +1 / -1 slipping in that direction
FRICTION_LOCKED = 0

# synchronizer phase (Modes.sy_phase)
SYNC_NEUTRAL = 0
SYNC_CONE = 1          # cone in contact, synchronizing
SYNC_FREE_FLY = 2      # speeds matched, sleeve free to move to the dogs
SYNC_ENGAGED = 3       # dog teeth engaged (the backlash row is active)
SYNC_PHASE_NAMES = ("neutral", "cone", "free_fly", "engaged")

# actuator vector u of a step (actuation.py)
U_THROTTLE = 0
U_BRAKE = 1
U_TORQUE_REQUEST = 2
U_FIRST_CLUTCH = 3     # then one per commanded friction clutch, then one per sleeve
