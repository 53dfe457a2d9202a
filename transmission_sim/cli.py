"""The ``transmission-sim`` command: parse, load, run, report. Errors become exit codes here only.

Exit codes: 0 success; 1 a run failed (a node died, named in the message); 2 bad input (file,
key or topic named); 3 lockstep timeout; 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from transmission_sim import __version__

EXIT_BAD_INPUT = 2


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    from transmission_sim.model.overrides import parse_set_items

    overrides = parse_set_items(args.set or [])
    if getattr(args, "duration", None) is not None:
        overrides["run.duration_s"] = float(args.duration)
    return overrides


def cmd_validate(args: argparse.Namespace) -> int:
    from transmission_sim.model import compile_scenario, load_scenario
    from transmission_sim.model.setup import build_housing

    scenario = load_scenario(args.scenario, overrides=_overrides(args))
    model = compile_scenario(scenario)
    if scenario.tcu.kind == "controller":
        from transmission_sim.control.loop import controller_from_scenario

        controller_from_scenario(scenario, model)  # checks the controller's parameters against the model
    scenario.initial_state(model)  # the static equilibrium: a shaft that cannot carry the mean torque, ...
    from transmission_sim.model import Simulator

    run = scenario.run  # the RK4 stability of every element at the substep (no compiling, no stepping)
    Simulator(model, exchange_step_s=run.exchange_step_s, substep_s=run.substep_s, output_rate_hz=run.output_rate_hz,
              engine_body=scenario.engine.body)
    housing = build_housing(scenario, model)  # checks the FRF inputs against meshes and bearings, and the band
    frf_name = "none" if housing is None else housing.frf.name
    print(f"{args.scenario}: ok ({len(model.body_names)} bodies, {len(model.coupling_names)} couplings, "
          f"{len(model.mesh_names)} meshes, {scenario.run.duration_s:g} s, FRF set {frf_name})")
    return 0


def cmd_modes(args: argparse.Namespace) -> int:
    from transmission_sim.model import load_model, load_scenario, modal_analysis

    path = Path(args.model)
    import yaml

    doc = yaml.safe_load(path.read_text()) if path.is_file() else None
    is_scenario = isinstance(doc, dict) and ("model" in doc or "base" in doc) and "bodies" not in doc
    model = load_scenario(path).model if is_scenario else load_model(path)
    modes = modal_analysis(model)
    if args.json:
        print(json.dumps({"body_names": list(modes.body_names),
                          "rigid_mode_count": int(modes.rigid_mode_count),
                          "frequencies_hz": [float(f) for f in modes.frequencies_hz],
                          "shapes": [[float(v) for v in row] for row in modes.shapes]}, indent=2))
        return 0
    width = max(len(n) for n in modes.body_names)
    print(f"{'mode':<{width}}  " + "  ".join(f"{i + 1:>9d}" for i in range(len(modes.frequencies_hz))))
    print(f"{'frequency (Hz)':<{width}}  " + "  ".join(f"{f:>9.1f}" for f in modes.frequencies_hz))
    for name, row in zip(modes.body_names, modes.shapes):
        print(f"{name:<{width}}  " + "  ".join(f"{v:>9.3f}" for v in row))
    print(f"({modes.rigid_mode_count} rigid-body mode(s) omitted; shapes referred to the engine side, max |entry| = 1)")
    return 0


def _compile_notice(scenario) -> None:
    """One line on stderr before a command that will JIT-compile the kernels of ``scenario``."""
    from transmission_sim.model import compile_scenario
    from transmission_sim.model.jit_cache import COMPILE_NOTICE, kernels_cached

    if not kernels_cached(compile_scenario(scenario)):
        print(f"transmission-sim: {COMPILE_NOTICE}", file=sys.stderr, flush=True)


def cmd_simulate(args: argparse.Namespace) -> int:
    from transmission_sim.model import load_scenario
    from transmission_sim.simulate import simulate

    scenario = load_scenario(args.scenario, overrides=_overrides(args))
    out = Path(args.out)
    if out.exists():
        raise FileExistsError(f"{out}: output already exists; choose a new --out")
    _compile_notice(scenario)
    from transmission_sim.progress import Progress

    dt = scenario.run.exchange_step_s
    with Progress("simulate", scenario.run.duration_s, enabled=False if args.quiet else None) as bar:
        summary = simulate(scenario, out, overrides=_overrides(args), progress=lambda done, _: bar.update(done * dt))
    print(f"steps            {summary.steps}\nsim time         {summary.sim_time_s:.3f} s\n"
          f"wall time        {summary.wall_time_s:.3f} s\nreal-time factor {summary.real_time_factor:.3f}\n"
          f"bag              {summary.bag_path}")
    return 130 if summary.interrupted else 0


def cmd_run(args: argparse.Namespace) -> int:
    from transmission_sim.launcher import RunError, run_nodes
    from transmission_sim.model import load_scenario

    overrides = _overrides(args)
    scenario = load_scenario(args.scenario, overrides=overrides)
    from transmission_sim.model import compile_scenario
    from transmission_sim.model.setup import build_housing

    build_housing(scenario, compile_scenario(scenario))  # FRF errors (file, item) before any node starts: exit 2
    _compile_notice(scenario)
    if args.realtime and not args.force:
        from transmission_sim.budget import check_realtime_budget

        cost = check_realtime_budget(Path(args.scenario), overrides)  # too heavy for the step: exit 2
        print(f"transmission-sim: step cost {cost * 1e3:.3g} ms of CPU, {cost / scenario.run.exchange_step_s:.0%} "
              f"of the {scenario.run.exchange_step_s * 1e3:g} ms step (without DDS)", file=sys.stderr)
    from transmission_sim.progress import Progress

    try:
        with Progress("run", scenario.run.duration_s, enabled=False if args.quiet else None) as bar:
            summary = run_nodes(Path(args.scenario), scenario, overrides, Path(args.out),
                                domain_id=args.domain_id, discovery=args.discovery, realtime=args.realtime,
                                late_policy=args.late_policy, rt_priority=args.rt_priority, cpu=args.cpu,
                                foxglove_port=args.foxglove_port if args.foxglove else None, progress=bar.update)
    except RunError as err:
        print(f"transmission-sim: run failed: {err}", file=sys.stderr)
        return err.code
    print(summary.to_text())
    return 130 if summary.interrupted else 0


def _note_incomplete(bag: Path) -> None:
    """One line on stderr when the bag's run did not complete (bag/run_end.py)."""
    from transmission_sim.bag import BagReader
    from transmission_sim.bag.run_end import incomplete_note

    with BagReader(bag) as reader:
        note = incomplete_note(reader.custom_data)
    if note:
        print(f"transmission-sim: note: {bag}: {note}", file=sys.stderr)


def _positive_number(text: str) -> float:
    """argparse type of ``indices --cycles``: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value > 0.0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"expected a number of engine cycles > 0, got {text!r}")
    return value


def _indices_order_track(args: argparse.Namespace) -> int:
    """``indices --order-track``: the window and run-up tables (text, or ``--json``), ``--plot`` PNG."""
    if not args.order_track:
        raise ValueError("--cycles and --plot go with --order-track")
    if args.shift_events or args.clunk or args.sound:
        raise ValueError("--order-track does not combine with --shift-events, --clunk or --sound")
    plot = Path(args.plot) if args.plot is not None else None
    if plot is not None and plot.exists():
        raise FileExistsError(f"{plot}: --plot file already exists; choose a new one")
    if plot is not None and not plot.parent.is_dir():
        raise FileNotFoundError(f"{plot}: --plot directory {plot.parent} does not exist")
    from transmission_sim.analysis.order_tracking import DEFAULT_CYCLES, order_track_from_bag

    _note_incomplete(Path(args.bag))
    cycles = DEFAULT_CYCLES if args.cycles is None else args.cycles
    table = order_track_from_bag(Path(args.bag), skip_s=args.skip, cycles=cycles)
    if plot is not None:
        from transmission_sim.report.order_figure import write_order_figure

        write_order_figure(table, plot)
    print(table.to_json() if args.json else table.to_text())
    return 0


def cmd_indices(args: argparse.Namespace) -> int:
    from transmission_sim.analysis import indices_from_bag

    if args.order_track or args.cycles is not None or args.plot is not None:
        return _indices_order_track(args)
    _note_incomplete(Path(args.bag))
    if args.mic is not None and args.sound is None:
        raise ValueError("--mic goes with --sound FILE")
    table = indices_from_bag(Path(args.bag), skip_s=args.skip)
    if not (args.shift_events or args.clunk or args.sound):
        print(table.to_json() if args.json else table.to_text())
        return 0
    doc: dict[str, Any] = json.loads(table.to_json())
    text = [table.to_text()]
    if args.shift_events:
        from transmission_sim.analysis.shift_events import event_rows, format_events, shift_events_from_bag

        events = [e for e in shift_events_from_bag(Path(args.bag)) if e.time_s >= table.skip_s]
        doc["shift_events"] = event_rows(events)
        text += ["", "shift events (000: engagement, disengagement, clutch start / end, torque zero-crossing)",
                 format_events(events)]
    if args.clunk:
        from transmission_sim.analysis.clunk import clunk_from_bag, format_table, to_json

        clunk = clunk_from_bag(Path(args.bag))
        doc["clunk"] = json.loads(to_json(clunk))
        text += ["", "clunk indices per event window (peak-to-peak and RMS of the housing acceleration)",
                 format_table(clunk)]
    if args.sound:
        from transmission_sim.sound.table import format_sound, sound_from_bag, sound_to_json

        sound = sound_from_bag(Path(args.bag), Path(args.sound), args.mic, skip_s=table.skip_s)
        doc["sound"] = sound_to_json(sound)
        text += ["", "sound per event window and for the run (ISO 532-1 loudness, DIN 45692 sharpness, "
                     "Daniel & Weber roughness)", format_sound(sound)]
    print(json.dumps(doc, indent=2) if args.json else "\n".join(text))
    return 0


def cmd_inspect(args: argparse.Namespace) -> int:
    from transmission_sim.inspect.commands import run

    return run(args.command, args)


def cmd_tcu_import(args: argparse.Namespace) -> int:
    from transmission_sim.bag.tcu_import import run

    return run(args)


def cmd_report(args: argparse.Namespace) -> int:
    from transmission_sim.report import make_report

    _note_incomplete(Path(args.bag))
    from transmission_sim.progress import Progress

    with Progress("report", 0, enabled=False if args.quiet else None, unit="figures") as bar:
        def drawn(done: int, planned: int) -> None:
            bar.total_s = planned
            bar.update(done)

        if args.mic is not None and args.sound is None:
            raise ValueError("--mic goes with --sound FRF")
        result = make_report(Path(args.bag), Path(args.out), skip_s=args.skip, progress=drawn,
                             sound_transfer=args.sound, microphone=args.mic)
    print(f"report           {result.out / 'summary.html'}\nfigures          {len(result.figures)} PNG")
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    from transmission_sim.paper import write_paper

    out, page, elapsed = write_paper(args.seed, Path(args.out), quick=args.quick)
    print(f"paper            {out / 'summary.html'}\ncompared         {len(page.comparisons)} results, "
          f"{len(page.not_reproduced)} not reproduced\nbuilt in         {elapsed:.0f} s")
    return 0


def cmd_listen(args: argparse.Namespace) -> int:
    from transmission_sim.sound import listen

    window = None
    if args.window:
        start, sep, end = args.window.partition(":")
        try:
            window = (float(start), float(end))
        except ValueError:
            sep = ""
        if not sep or not window[1] > window[0]:  # type: ignore[index]
            raise ValueError(f"--window {args.window!r}: expected START:END in seconds, START < END")
    if args.sound is None and args.channel is None:
        raise ValueError("give --channel CH (a housing channel) or --sound FRF [--mic NAME] (a microphone)")
    if args.sound is not None and args.channel is not None:
        raise ValueError("--channel is a housing channel; with --sound, name the microphone with --mic")
    if args.mic is not None and args.sound is None:
        raise ValueError("--mic goes with --sound FRF")
    res = listen(Path(args.bag), args.channel if args.sound is None else args.mic, Path(args.out), rate_hz=args.rate,
                 full_scale=args.full_scale, window_s=window, sound_transfer=args.sound, event=args.event)
    c = res.calibration
    print(f"wav              {res.wav} ({c.sample_rate_hz} Hz from {c.source_rate_hz:g} Hz, 32-bit float)\n"
          f"full scale       1.0 = {c.full_scale:g} {c.unit} ({res.calibration_file})\n"
          f"signal           {c.quantity}: peak {res.peak:.4g} {c.unit}, RMS {res.rms:.4g} {c.unit}, "
          f"{c.start_s:g}-{c.end_s:g} s" + (f"\nevent            {c.event}" if c.event else ""))
    return 0


def cmd_fmu(args: argparse.Namespace) -> int:
    from transmission_sim.fmu import build_fmu
    from transmission_sim.fmu.build import MODEL_IDENTIFIER

    out = build_fmu(Path(args.scenario), Path(args.out), _overrides(args), fmi_version=args.fmi)
    print(f"fmu              {out} (FMI {args.fmi}.0 co-simulation, model identifier {MODEL_IDENTIFIER}, "
          f"{out.stat().st_size / 1e6:.2f} MB)\nneeds           CPython 3.11 with transmission_sim installed "
          "on the importing machine (docs/fmu.md)")
    return 0


def cmd_bag(args: argparse.Namespace) -> int:
    from transmission_sim.bag.recover import recover

    print(recover(Path(args.bag)).to_text())
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from transmission_sim.sweep.command import run

    return run(args)


def cmd_ensemble(args: argparse.Namespace) -> int:
    from transmission_sim.sweep.ensemble_command import run

    return run(args)


def build_parser() -> argparse.ArgumentParser:
    from transmission_sim.nodes.pacing import DEFAULT_RT_PRIORITY

    parser = argparse.ArgumentParser(prog="transmission-sim", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"transmission-sim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    def scenario_args(p: argparse.ArgumentParser, out: bool) -> None:
        p.add_argument("scenario", help="scenario YAML (config/scenarios/...)")
        if out:
            p.add_argument("--out", required=True, metavar="DIR", help="output bag directory (must not exist)")
            p.add_argument("--duration", type=float, metavar="S", help="override run.duration_s (s)")
            p.add_argument("--quiet", action="store_true",
                           help="no progress line on stderr (it is shown only on a terminal, for work over 2 s)")
        p.add_argument("--set", action="append", metavar="PATH=VALUE",
                       help="override a scenario or model value by dotted path, e.g. model.couplings.drag_od.coefficient_nms_rad=2e-3")

    p = sub.add_parser("run", help="run the ROS 2 nodes as separate processes, recorded to a bag")
    scenario_args(p, out=True)
    p.add_argument("--domain-id", type=int, metavar="N", help="ROS_DOMAIN_ID of this run (default: $ROS_DOMAIN_ID or per run)")
    p.add_argument("--discovery", choices=("localhost", "subnet"), default="localhost",
                   help="DDS discovery range (default localhost; subnet only on purpose, for a HIL network)")
    p.add_argument("--realtime", action="store_true",
                   help="pace the integrator on the wall clock with held inputs (HIL surrogate) instead of lockstep")
    p.add_argument("--late-policy", choices=("catch_up", "drop"), default="catch_up",
                   help="realtime: a late step catches up (keep absolute deadlines) or drops the missed deadlines")
    p.add_argument("--rt-priority", type=int, default=DEFAULT_RT_PRIORITY, metavar="N",
                   help=f"realtime: SCHED_FIFO priority of the integrator (default {DEFAULT_RT_PRIORITY}; 0 = normal "
                        "scheduling; the log says when the OS refuses)")
    p.add_argument("--cpu", type=int, default=-1, metavar="N", help="realtime: pin the integrator to this CPU (-1 = no pinning)")
    p.add_argument("--force", action="store_true",
                   help="realtime: run even when the measured step cost exceeds 70 %% of the exchange step")
    p.add_argument("--foxglove", action="store_true",
                   help="also serve the topics to Foxglove (WebSocket on 127.0.0.1, see docs/live_inspection.md)")
    p.add_argument("--foxglove-port", type=int, default=8765, metavar="PORT", help="port of the Foxglove WebSocket server (default 8765)")
    p.set_defaults(func=cmd_run)
    p = sub.add_parser("simulate", help="same physics and bag format, no ROS")
    scenario_args(p, out=True)
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("indices", help="rattle indices per gear mesh from a bag")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--json", action="store_true",
                   help="one JSON document on stdout (indices per mesh, and the events / clunk windows asked for)")
    p.add_argument("--skip", type=float, default=None, metavar="S", help="transient skipped (s); default: the run's indices.skip_s")
    p.add_argument("--shift-events", action="store_true", help="also the shift events found (000 event kinds)")
    p.add_argument("--clunk", action="store_true", help="also peak-to-peak / RMS housing acceleration per event window")
    p.add_argument("--sound", default=None, metavar="FRF",
                   help="also loudness, sharpness and roughness at a microphone per event window and for the run, "
                        "through this sound-transfer set (CSV / UFF58, e.g. config/sound/synthetic_sound_p1.csv)")
    p.add_argument("--mic", default=None, metavar="NAME", help="--sound: the set's microphone (default its first)")
    p.add_argument("--order-track", action="store_true",
                   help="instead: indices per window of engine cycles against engine speed, and a run-up table "
                        "in 25 rpm bins (docs/reports_and_sweeps.md)")
    p.add_argument("--cycles", type=_positive_number, default=None, metavar="N",
                   help="--order-track: engine cycles of 2 crank revolutions (4 pi rad) per window (default 4)")
    p.add_argument("--plot", default=None, metavar="FILE.png",
                   help="--order-track: also write a PNG of relative acceleration p-p and RI against engine speed "
                        "(must not exist)")
    p.set_defaults(func=cmd_indices)
    p = sub.add_parser("modes", help="natural frequencies and mode shapes of the linearized model")
    p.add_argument("model", help="model or scenario YAML")
    p.add_argument("--json", action="store_true", help="frequencies (Hz) and mode shapes as one JSON document")
    p.set_defaults(func=cmd_modes)
    p = sub.add_parser("validate", help="check a scenario, its model and its FRF set")
    scenario_args(p, out=False)
    p.set_defaults(func=cmd_validate)
    from transmission_sim.bag.tcu_import import add_arguments as add_tcu_import_arguments
    from transmission_sim.inspect.commands import COMMANDS as INSPECT_COMMANDS
    from transmission_sim.inspect.commands import add_arguments as add_inspect_arguments

    for name, help_text in INSPECT_COMMANDS.items():  # topics, echo, hz, diag, foxglove
        p = sub.add_parser(name, help=help_text)
        add_inspect_arguments(name, p)
        p.set_defaults(func=cmd_inspect)
    p = sub.add_parser("tcu-import", help="CSV of recorded TCU variables -> /tcu/command bag (tcu: {kind: bag})")
    add_tcu_import_arguments(p)
    p.set_defaults(func=cmd_tcu_import)
    p = sub.add_parser("bag", help="bag maintenance: 'recover DIR' rebuilds a bag left unfinished by a crash")
    p.add_argument("action", choices=["recover"], help="recover: rebuild metadata.yaml and the summary from every complete message")
    p.add_argument("bag", help="bag directory without metadata.yaml (its writer died)")
    p.set_defaults(func=cmd_bag)
    p = sub.add_parser("report", help="PNG figures + summary page (Markdown, HTML) of a bag")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--out", required=True, metavar="DIR", help="report directory (must not exist)")
    p.add_argument("--quiet", action="store_true", help="no progress line on stderr (shown only on a terminal)")
    p.add_argument("--skip", type=float, default=None, metavar="S", help="transient skipped by the indices (s); default: the run's indices.skip_s")
    p.add_argument("--sound", default=None, metavar="FRF",
                   help="also the sound at a microphone through this sound-transfer set: loudness / sharpness per "
                        "event and a WAV with an audio player for the run and every event")
    p.add_argument("--mic", default=None, metavar="NAME", help="--sound: the set's microphone (default its first)")
    p.set_defaults(func=cmd_report)
    p = sub.add_parser("listen", help="a housing channel or a microphone's sound pressure as a calibrated WAV")
    p.add_argument("bag", help="bag directory")
    p.add_argument("--channel", default=None, help="a /housing/acceleration channel name")
    p.add_argument("--sound", default=None, metavar="FRF",
                   help="instead: the sound pressure at a microphone through this sound-transfer set (CSV / UFF58)")
    p.add_argument("--mic", default=None, metavar="NAME", help="--sound: the set's microphone (default its first)")
    p.add_argument("--event", type=int, default=None, metavar="N",
                   help="event window N of the clunk table (1-based, as indices --sound lists them), "
                        "with 0.25 s before and after")
    p.add_argument("--out", required=True, metavar="FILE.wav", help="WAV file (must not exist); calibration in FILE.json")
    p.add_argument("--rate", type=int, default=48000, choices=[44100, 48000], help="audio sample rate (Hz)")
    p.add_argument("--full-scale", type=float, default=None, metavar="M_S2",
                   help="signal at digital full scale (m/s^2, or Pa with --sound); default the peak rounded up to 1/2/5 x 10^k")
    p.add_argument("--window", default=None, metavar="START:END", help="sim-time window (s); default the whole run")
    p.set_defaults(func=cmd_listen)
    p = sub.add_parser("fmu", help="the scenario's driveline as an FMI 2.0 / 3.0 co-simulation FMU (docs/fmu.md)")
    p.add_argument("scenario", help="scenario YAML (config/scenarios/...)")
    p.add_argument("--out", required=True, metavar="FILE.fmu", help="FMU file (must not exist)")
    p.add_argument("--fmi", type=int, default=2, help="FMI version: 2 (pythonfmu) or 3 (pythonfmu3)")
    p.add_argument("--duration", type=float, metavar="S", help="override run.duration_s: the default experiment's stop (s)")
    p.add_argument("--set", action="append", metavar="PATH=VALUE",
                   help="override a scenario or model value by dotted path, baked into the FMU")
    p.set_defaults(func=cmd_fmu)
    p = sub.add_parser("paper", help="one seed paper's reproduced results beside the paper's values (Markdown, HTML)")
    p.add_argument("seed", choices=["000", "001", "002", "003", "004"], help="seed paper (../shared/seeds/README.md)")
    p.add_argument("--out", required=True, metavar="DIR", help="page directory (must not exist)")
    p.add_argument("--quick", action="store_true", help="shortened runs (a smoke test of the page, not its numbers)")
    p.set_defaults(func=cmd_paper)
    from transmission_sim.sweep.command import add_arguments as add_sweep_arguments

    p = sub.add_parser("sweep", help="parameter study: offline runs on all cores or a Dask cluster, resumable")
    add_sweep_arguments(p)
    p.set_defaults(func=cmd_sweep)
    from transmission_sim.sweep.ensemble_command import add_arguments as add_ensemble_arguments

    p = sub.add_parser("ensemble", help="N runs, torque perturbed by 1e-9: mean and confidence interval of the rattle indices")
    add_ensemble_arguments(p)
    p.set_defaults(func=cmd_ensemble)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from transmission_sim.analysis.errors import AnalysisError
    from transmission_sim.bag import BagError
    from transmission_sim.model import ModelError
    from transmission_sim.model.housing import HousingError
    from transmission_sim.paper.core import PaperError

    try:
        return int(args.func(args))
    except (ModelError, BagError, HousingError, AnalysisError, PaperError, FileExistsError, FileNotFoundError,
            ValueError) as err:
        print(f"transmission-sim: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("transmission-sim: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of stdout went away (`indices --json | head`): stop quietly
        return _stdout_closed()


EXIT_BROKEN_PIPE = 128 + 13
"""Exit code when stdout's reader closed the pipe: as a process killed by SIGPIPE, what a shell
pipeline expects of ``cmd | head``."""


def _stdout_closed() -> int:
    """Point stdout at /dev/null, so that the interpreter's final flush of the lost pipe raises no
    second BrokenPipeError (Python docs, "Note on SIGPIPE"), and return :data:`EXIT_BROKEN_PIPE`."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return EXIT_BROKEN_PIPE


if __name__ == "__main__":
    sys.exit(main())
