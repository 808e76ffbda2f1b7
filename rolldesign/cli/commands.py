"""The commands of the ``rolldesign`` command line, one function each (``args`` -> exit status)."""

from __future__ import annotations

import argparse
import json

from ..errors import InputError

# The model (CasADi, pint, matplotlib) is imported when the commands run,
# inside `main`'s error handling, so a Ctrl-C while it loads exits 130 with one line like any other.


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from ..car.files import load
    from ..model.evaluation import evaluate
    from ..model.guards import operating_point
    from ..report import json_safe, metrics_report

    vehicle, design = load(args.file)
    speed, a_y = operating_point(args.speed, args.lateral_acceleration)
    result = evaluate(vehicle, design, speed, a_y)
    if args.json:
        print(json.dumps(json_safe(result), indent=2))
    else:
        from ..car.tyre_input import tyre_file_report

        print(metrics_report(result, speed, a_y))
        print("\n".join(["", *tyre_file_report(vehicle)]) if vehicle.tyre is not None else "", end="")
    return 0


def _cmd_optimize(args: argparse.Namespace) -> int:
    from importlib.resources import files

    from ..optimization import load_study, optimize
    from ..output import output_folder, save_figure, write_json

    path = args.study or str(files("rolldesign") / "examples" / "default_study.toml")
    study = load_study(path)
    folder = output_folder(args.out) if args.out else None
    result = optimize(
        study,
        starts=args.starts,
        seed=args.seed,
        verbose=args.verbose,
        workers=args.workers,
        method=args.method,
        progress=False if args.quiet else None,  # a bar of the starts on a terminal
    )
    data = result.to_dict(timing=False)  # byte-identical output for the same study
    written = [result.to_csv(args.csv)] if args.csv else []
    if folder is not None:
        from ..car.carfile import save
        from ..plots.comparison import save_comparison_figures
        from ..plots.optimum import design_change_figure

        title = f"{study.name}: the study's car with the design optimize returned ({result.design_status})"
        written += [write_json(folder / "result.json", data), save(folder / "car.toml", *result.car, title=title)]
        written.append(save_figure(design_change_figure(study, result), folder / "design_change.png", dpi=120))
        written += save_comparison_figures(result, folder)
    if args.json:
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print(f"study: {path}")
        print(result.report())
        if written:
            print(f"\nwrote {', '.join(str(path) for path in written)}")
    return 0 if result.success else 1


def _cmd_check(args: argparse.Namespace) -> int:
    from ..optimization.requirements import check

    result = check(args.study, args.design)
    print(json.dumps(result.to_dict(), indent=2, allow_nan=False) if args.json else result.table())
    return 0 if result.passed else 1


DEFAULT_SENSITIVITY_METRICS = ("understeer_gradient", "damping_ratio", "natural_frequency", "roll_gradient")


def _cmd_sensitivity(args: argparse.Namespace) -> int:
    from ..analysis.local_sensitivity import sensitivity
    from ..car.files import load
    from ..output import output_folder, save_figure, write_json

    vehicle, design = load(args.file)
    metrics = [m.strip() for m in args.metrics.split(",")] if args.metrics else list(DEFAULT_SENSITIVITY_METRICS)
    folder = output_folder(args.out) if args.out else None
    result = sensitivity(vehicle, design, args.speed, metrics=metrics, lateral_acceleration=args.lateral_acceleration)
    if folder is not None:
        write_json(folder / "sensitivity.json", result.to_dict())
        save_figure(
            result.figure(metrics, top=args.top, parameters=args.parameters), folder / "sensitivity.png", dpi=120
        )
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        print("\n\n".join(result.table(m, args.top, args.parameters) for m in metrics))
        if folder is not None:
            print(f"\nwrote {folder / 'sensitivity.json'} and {folder / 'sensitivity.png'}")
    return 0


def _cmd_response(args: argparse.Namespace) -> int:
    from ..analysis.transient import modes, transient_metrics
    from ..car.files import load
    from ..model.guards import operating_point
    from ..output import output_folder, write_json
    from ..report import json_safe, response_report

    vehicle, design = load(args.file)
    speed, a_y = operating_point(args.speed, args.lateral_acceleration)
    mode = modes(vehicle, design, speed, a_y)
    metrics = transient_metrics(vehicle, design, speed, a_y)
    print(response_report(mode, metrics))
    if args.out is not None:
        from ..plots import save_response_figures

        out = output_folder(args.out)
        figures = save_response_figures(vehicle, design, speed, out, a_y)
        data = {
            "speed": speed,
            "lateral_acceleration": a_y,
            "metrics": json_safe(metrics),
            "two_dof_natural_frequency": mode.two_dof_natural_frequency,
            "two_dof_damping_ratio": mode.two_dof_damping_ratio,
            "eigenvalues": [[z.real, z.imag] for z in mode.eigenvalues.astype(complex)],
            "yaw_mode_participation": mode.yaw_mode_participation,
            "figures": [p.name for p in figures],
        }
        write_json(out / "response.json", json_safe(data))
        print(f"wrote {', '.join(p.name for p in figures)} and response.json to {out}")
    return 0


def _cmd_handling(args: argparse.Namespace) -> int:
    from ..analysis.diagram import handling_diagram
    from ..car.files import load
    from ..model.guards import operating_point
    from ..units import convert

    vehicle, design = load(args.file)
    speed, _ = operating_point(args.speed)
    if args.max_lateral_acceleration is None:
        diagram = handling_diagram(vehicle, design, speed, points=args.points)
    else:
        _, top = operating_point(speed, args.max_lateral_acceleration)
        if top <= 0:
            raise InputError(
                f"--max-lateral-acceleration = {args.max_lateral_acceleration!r}: expected a lateral acceleration > 0"
            )
        diagram = handling_diagram(vehicle, design, speed, [top * i / (args.points - 1) for i in range(args.points)])
    written = diagram.save(args.out)
    g = lambda a: convert(a, "m/s**2", "g")
    a_y = diagram.lateral_acceleration
    print(
        f"handling diagram at V = {convert(speed, 'm/s', 'km/h'):.4g} km/h ({diagram.kind} tyres): "
        f"{a_y.size} points, a_y = {g(a_y.min()):.3g} to {g(a_y.max()):.3g} g"
    )
    print(
        f"understeer gradient at 0 g: {convert(diagram.linear_understeer_gradient, 'rad/(m/s**2)', 'deg/g'):.4g} deg/g"
    )
    if diagram.lateral_acceleration_limit is None:
        print("lateral acceleration limit: none (linear tyres do not saturate)")
    else:
        behaviour = "limit understeer" if diagram.limit_axle == "front" else "limit oversteer"
        print(
            f"lateral acceleration limit: {g(diagram.lateral_acceleration_limit):.4g} g "
            f"({diagram.limit_axle} axle saturates first: {behaviour}; limit_balance = {diagram.limit_balance:.3g})"
        )
    print("wrote " + ", ".join(str(path) for path in written))
    return 0


def _cmd_tyre(args: argparse.Namespace) -> int:
    from ..analysis.tyre_data import tyre_report
    from ..plots.tyre import save_tyre_figure

    curves, text = tyre_report(args.file, args.loads)
    print(text)
    if args.out:
        print(f"wrote {save_tyre_figure(curves, args.out)}")
    return 0


def _cmd_calibrate(args: argparse.Namespace) -> int:
    import re

    from ..calibration import calibrate
    from ..car.carfile import save
    from ..car.files import load
    from ..car.test_files import read_test
    from ..output import output_folder, save_figure, write_json

    vehicle, design = load(args.file)
    tests = [read_test(path) for path in args.tests]
    calibration = calibrate(vehicle, design, tests, parameters=args.parameters)
    data = calibration.to_dict()
    written = []
    if args.out:
        folder = output_folder(args.out)
        provenance = [f"calibrated from {args.file} by rolldesign calibrate"]
        provenance += [f"test {t.source} sha256 {t.sha256}" for t in tests]
        written.append(save(folder / "car.toml", calibration.vehicle, calibration.design, title="\n".join(provenance)))
        written.append(write_json(folder / "calibration.json", data))
        for name, figure in calibration.figures().items():
            stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "test"
            written.append(save_figure(figure, folder / f"overlay_{stem}.png", dpi=110))
    if args.json:
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print(calibration.report())
        if written:
            print(f"\nwrote {', '.join(str(path) for path in written)}")
    return 0 if calibration.converged else 1
