"""Command line: ``uprush run``, ``uprush cases``, ``uprush show``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import List, Optional

import typer

from . import case as case_mod

app = typer.Typer(add_completion=False, no_args_is_help=True, help="SPH simulation of solitary-wave run-up.")


def _load(case: str, settings: list[str]):
    try:
        return case_mod.apply_overrides(case_mod.load(case), settings or [])
    except case_mod.CaseError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)


@app.command()
def run(
    case: str = typer.Argument(..., help="built-in case name (see `uprush cases`) or path to a TOML case file"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory [default: runs/<case name>]"),
    set_: List[str] = typer.Option([], "--set", "-s", help="override a field, e.g. --set wave.height_ratio=0.2"),
    threads: Optional[int] = typer.Option(None, "--threads", "-t", min=1, help="numba threads [default: all cores]"),
    progress: bool = typer.Option(True, help="show a progress bar"),
):
    """Run one case and write summary.json, timeseries.csv, particle snapshots and paddle.png."""
    c = _load(case, set_)
    try:
        case_mod.resolve(c)
    except case_mod.CaseError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(2)
    import numba

    if threads:
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    from .model import Model
    from .simulation import InstabilityError, Simulation

    out = out or Path("runs") / c.name
    typer.echo(f"uprush: case {c.name} ({c.dim}-D), {numba.get_num_threads()} thread(s), output in {out}")
    model = Model(c)
    typer.echo(f"  {model.n_fluid} fluid + {model.n_wall} wall particles, end time {model.resolved.end_time:.3f} s")
    sim = Simulation(model, out_dir=out, progress=progress)
    try:
        s = sim.run()
    except InstabilityError as err:
        typer.echo(f"error: {err}", err=True)
        raise typer.Exit(3)
    typer.echo(
        f"  R/D = {s['R_over_D']:.4f} (run-up law {s['runup_law_R_over_D']:.4f}) at t = {s['t_runup_s']:.3f} s; "
        f"breaking: {s['breaking']}; u_max = {s['u_max']:.3f} m/s; omega_max = {s['omega_max']:.1f} 1/s"
    )
    typer.echo(f"  {s['steps']} steps in {s['wall_s']:.1f} s, {s['particle_steps_per_s'] / 1e6:.3f} M particle-steps/s")


@app.command()
def cases():
    """List the built-in cases."""
    for name in case_mod.builtin_names():
        c = case_mod.load(name)
        typer.echo(
            f"{name:20s} {c.dim}-D  H/D = {c.wave.height_ratio:<6g} beta = {c.tank.beach_angle_deg:<5g} "
            f"D = {c.tank.depth:<6g} dx = {c.particles.spacing:<6g} viscosity = {c.physics.viscosity}"
        )


@app.command()
def show(
    case: str = typer.Argument(..., help="built-in case name or TOML file"),
    set_: List[str] = typer.Option([], "--set", "-s", help="override a field"),
    resolved: bool = typer.Option(False, "--resolved", help="also print the derived numbers (h, c0, tank sizes)"),
):
    """Print the fully resolved case as TOML."""
    c = _load(case, set_)
    typer.echo(c.to_toml())
    if resolved:
        try:
            typer.echo(json.dumps(case_mod.resolve(c).as_dict(), indent=2, default=float))
        except case_mod.CaseError as err:
            typer.echo(f"error: {err}", err=True)
            raise typer.Exit(2)


if __name__ == "__main__":
    app()
