"""Child process of the ``startup`` benchmark: import, load, compile, Simulator.warm_up().

Prints one JSON line with its own phase times (s) and exits. The parent times the whole process
from just before it is spawned to the moment this line arrives.
"""

import time

_T0 = time.perf_counter()

import json  # noqa: E402
import sys  # noqa: E402

from transmission_sim.model import Simulator, compile_model, load_scenario  # noqa: E402

_T1 = time.perf_counter()
scn = load_scenario(sys.argv[1])
cm = compile_model(scn.model, contact=scn.run.contact, sigma_1_m=scn.run.sigma_1_m)
sim = Simulator(cm, exchange_step_s=scn.run.exchange_step_s, substep_s=scn.run.substep_s,
                output_rate_hz=scn.run.output_rate_hz, engine_body=scn.engine.body)
_T2 = time.perf_counter()
sim.warm_up()
_T3 = time.perf_counter()
print(json.dumps({"import_s": _T1 - _T0, "load_compile_s": _T2 - _T1, "warm_up_s": _T3 - _T2}), flush=True)
