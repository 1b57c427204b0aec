"""Bad input is refused before any work starts: exit code 2, one message naming the field
and the allowed range, nothing written, no traceback.  Plus property tests of the validator."""

import math

import pytest
import tomli_w
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from uprush import case
from uprush.cli import app

BASE = {
    "name": "tiny", "dim": 2,
    "tank": {"depth": 0.2, "beach_angle_deg": 20.0},
    "wave": {"height_ratio": 0.2, "settle_time": 0.2},
    "particles": {"spacing": 0.02},
    "time": {"end_time": 0.5},
}


def _merge(base, patch):
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for k, v in patch.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k].update(v)
        else:
            out[k] = v
    return out


def _toml(patch):
    return tomli_w.dumps(_merge(BASE, patch))


# (id, TOML text, text the message must contain)
BAD = [
    ("unknown-top-key", _toml({"bogus": 1}), "bogus"),
    ("unknown-section", _toml({"solver": {"x": 1}}), "solver"),
    ("misspelt-key", _toml({"wave": {"heigth_ratio": 0.1}}), "wave.heigth_ratio"),
    ("dim-4", _toml({"dim": 4}), "dim"),
    ("dim-text", _toml({"dim": "3d"}), "dim"),
    ("name-space", _toml({"name": "a b"}), "name"),
    ("name-empty", _toml({"name": ""}), "name"),
    ("section-not-table", _toml({"physics": 3}), "physics"),
    ("depth-negative", _toml({"tank": {"depth": -0.1}}), "tank.depth"),
    ("depth-text", _toml({"tank": {"depth": "deep"}}), "tank.depth"),
    ("depth-unresolved", _toml({"tank": {"depth": 0.05}}), "tank.depth"),
    ("beach-flat", _toml({"tank": {"beach_angle_deg": 0.5}}), "tank.beach_angle_deg"),
    ("beach-steep", _toml({"tank": {"beach_angle_deg": 75.0}}), "tank.beach_angle_deg"),
    ("width-unresolved", _toml({"dim": 3, "tank": {"width": 0.05}}), "tank.width"),
    ("runup-above-tank", _toml({"tank": {"height": 0.21}}), "tank.height"),
    ("wave-does-not-fit", _toml({"tank": {"l1": 0.05}}), "tank.l1"),
    ("l1-negative", _toml({"tank": {"l1": -1.0}}), "tank.l1"),
    ("wave-too-high", _toml({"wave": {"height_ratio": 0.9}}), "wave.height_ratio"),
    ("wave-zero", _toml({"wave": {"height_ratio": 0.0}}), "wave.height_ratio"),
    ("wave-unresolved", _toml({"wave": {"height_ratio": 0.05}}), "wave.height_ratio"),
    ("settle-negative", _toml({"wave": {"settle_time": -1.0}}), "wave.settle_time"),
    ("wave-theory", _toml({"wave": {"theory": "stokes"}}), "wave.theory"),
    ("damping-huge", _toml({"wave": {"settle_damping": 50.0}}), "wave.settle_damping"),
    ("spacing-zero", _toml({"particles": {"spacing": 0.0}}), "particles.spacing"),
    ("h-factor", _toml({"particles": {"h_factor": 3.0}}), "particles.h_factor"),
    ("viscosity-name", _toml({"physics": {"viscosity": "turbulent"}}), "physics.viscosity"),
    ("nu-negative", _toml({"physics": {"nu": -1e-6}}), "physics.nu"),
    ("alpha-large", _toml({"physics": {"alpha": 2.0}}), "physics.alpha"),
    ("diffusion-text", _toml({"physics": {"density_diffusion": "yes"}}), "physics.density_diffusion"),
    ("c0-too-slow", _toml({"physics": {"c0": 1.0}}), "physics.c0"),
    ("c0-factor", _toml({"physics": {"c0_factor": 1.0}}), "physics.c0_factor"),
    ("c0-fourtakas-series", _toml({"physics": {"c0": 6.0, "density_diffusion": True}}), "7 g 2h / c0^2"),
    ("rho0-inf", _toml({"physics": {"rho0": math.inf}}), "physics.rho0"),
    ("g-nan", _toml({"physics": {"g": math.nan}}), "physics.g"),
    ("wall-ratio", _toml({"physics": {"wall_spacing_ratio": 10.0}}), "physics.wall_spacing_ratio"),
    ("cfl", _toml({"time": {"cfl": 1.5}}), "time.cfl"),
    ("end-negative", _toml({"time": {"end_time": -2.0}}), "time.end_time"),
    ("max-steps-float", _toml({"time": {"max_steps": 1.5}}), "time.max_steps"),
    ("sample-zero", _toml({"output": {"sample_interval": 0.0}}), "output.sample_interval"),
    ("sample-coarse", _toml({"output": {"sample_interval": 0.2}}), "output.sample_interval"),
    ("l1-huge", _toml({"tank": {"l1": 5000.0}}), "tank.l1"),
    ("profile-before-paddle", _toml({"output": {"profile_t_star": [-50.0]}}), "output.profile_t_star[0]"),
    ("profile-after-end", _toml({"output": {"profile_t_star": [0.0, 40.0]}}), "output.profile_t_star[1]"),
    ("gauge-outside", _toml({"output": {"gauges": [100.0]}}), "output.gauges[0]"),
    ("gauges-text", _toml({"output": {"gauges": "here"}}), "output.gauges"),
    ("neighbours-negative", _toml({"output": {"runup_min_neighbours": -3}}), "output.runup_min_neighbours"),
]


@pytest.mark.parametrize("text, field", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_case_file_is_refused_before_any_work(tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(out), "--no-progress"])
    assert result.exit_code == 2, result.output
    assert field in result.output
    assert "allowed" in result.output  # the allowed range (or the allowed names)
    assert "Traceback" not in result.output
    assert not out.exists()


def test_malformed_toml_reports_line_and_column(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('name = "x"\n[tank]\ndepth = = 0.4\n')
    result = CliRunner().invoke(app, ["run", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert "line 3, column 9" in result.output and not (tmp_path / "out").exists()


def test_every_problem_reported_at_once(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(_toml({"tank": {"depth": -1.0}, "physics": {"viscosity": "x"}, "time": {"cfl": 2.0}}))
    result = CliRunner().invoke(app, ["run", str(path)])
    assert result.exit_code == 2
    for field in ("tank.depth", "physics.viscosity", "time.cfl"):
        assert field in result.output


@pytest.mark.parametrize("args, text", [
    (["--set", "wave.height_ratio"], "expected key=value"),
    (["--set", "wave.height=0.2"], "wave.height"),
    (["--checkpoint-every", "5 parsecs"], "--checkpoint-every"),
])
def test_bad_options_are_refused(tmp_path, args, text):
    result = CliRunner().invoke(app, ["run", "demo", "--out", str(tmp_path / "out"), *args])
    assert result.exit_code == 2 and text in result.output
    assert not (tmp_path / "out").exists()


def test_debug_shows_the_traceback(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(_toml({"tank": {"depth": -1.0}}))
    result = CliRunner().invoke(app, ["--debug", "run", str(path)])
    assert isinstance(result.exception, case.CaseError)


# -- property tests ----------------------------------------------------------

valid_cases = st.fixed_dictionaries({
    "name": st.from_regex(r"[A-Za-z0-9_.-]{1,20}", fullmatch=True),
    "dim": st.sampled_from([2, 3]),
    "tank": st.fixed_dictionaries({
        "depth": st.floats(0.1, 1.0), "beach_angle_deg": st.floats(3.0, 45.0), "width": st.floats(0.2, 1.0),
    }),
    "wave": st.fixed_dictionaries({
        "height_ratio": st.floats(0.05, 0.7), "settle_time": st.floats(0.0, 5.0),
        "settle_damping": st.floats(0.0, 1.0),
    }),
    "particles": st.fixed_dictionaries({"spacing": st.floats(0.002, 0.05), "h_factor": st.floats(1.0, 2.0)}),
    "physics": st.fixed_dictionaries({
        "viscosity": st.sampled_from(["sps", "artificial", "laminar"]), "density_diffusion": st.booleans(),
        "alpha": st.floats(0.0, 1.0), "c0_factor": st.floats(3.0, 100.0),
        "wall_spacing_ratio": st.floats(1.0, 4.0),
    }),
    "time": st.fixed_dictionaries({"cfl": st.floats(0.05, 1.0)}, optional={"end_time": st.floats(0.1, 100.0)}),
    "output": st.fixed_dictionaries({"sample_interval": st.floats(1e-3, 1.0),
                                     "gauges": st.lists(st.floats(0.1, 2.0), max_size=3)}),
})


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(valid_cases)
def test_valid_cases_round_trip_through_toml(data):
    c = case.from_dict(data)
    assume(not case.check(c))
    again = case.from_toml(c.to_toml())
    assert again == c
    assert case.resolve(again) == case.resolve(c)


toml_scalars = st.one_of(
    st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True), st.booleans(), st.text(max_size=8),
)
keys = st.one_of(st.sampled_from(["name", "dim", "tank", "wave", "particles", "physics", "time", "output",
                                  "depth", "spacing", "height_ratio", "viscosity", "gauges", "c0", "l1"]),
                 st.text(min_size=1, max_size=6))
toml_values = st.recursive(toml_scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(keys, inner, max_size=4)), max_leaves=12)


@settings(max_examples=300, deadline=None)
@given(st.dictionaries(keys, toml_values, max_size=6))
def test_validator_never_crashes_on_random_toml(data):
    text = tomli_w.dumps(data)
    try:
        c = case.from_toml(text)
        case.resolve(c)
    except case.CaseError as err:
        assert err.problems and all(isinstance(p, str) for p in err.problems)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=60))
def test_validator_never_crashes_on_random_text(text):
    try:
        case.resolve(case.from_toml(text))
    except case.CaseError as err:
        assert err.problems
    else:  # a text the validator accepts is a case that survives its own case.toml
        c = case.from_toml(text)
        assert case.from_toml(c.to_toml()) == c
