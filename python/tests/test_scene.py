"""Purpose: whirlbench.Scene holds core's SI fields and derived groups, and refuses a bad field
with the very message the command line prints for the same scene file."""
import pytest

import whirlbench as wb
from conftest import same_bits

FIELDS = ["mass", "disk_radius", "bore_radius", "contact_stiffness", "contact_damping", "friction",
          "spin", "bending_frequency", "bending_damping"]


def scene_toml(values, initial=None):
    text = "".join(f"{k} = {values[k]!r}\n" for k in FIELDS)
    if initial:
        text += "[initial]\n" + "".join(f"{k} = {v!r}\n" for k, v in initial.items())
    return text


def test_defaults_and_groups():
    s = wb.Scene()
    assert (s.mass, s.disk_radius, s.bore_radius, s.spin) == (1.0, 0.5, 0.6, -4.0)
    assert same_bits(s.gap, 0.6 - 0.5)
    assert same_bits(s.omega_bar, 0.5 * 4.0 / ((0.6 - 0.5) * 10.0))
    assert same_bits(s.kappa, 1e6 / (1.0 * 10.0 * 10.0))
    assert s.scaled()["mu"] == 0.2


def test_scene_json_matches_cli(cli, tmp_path):
    vals = dict(mass=2.0, disk_radius=0.4, bore_radius=0.47, contact_stiffness=3e5,
                contact_damping=0.2, friction=0.3, spin=-7.0, bending_frequency=12.0,
                bending_damping=0.05)
    f = tmp_path / "scene.toml"
    f.write_text(scene_toml(vals))
    s = wb.Scene(**vals)
    out = cli.json("reference", "precession-rate", "--scene", f, "--Omega0", "1.5", "--tau", "0")
    assert same_bits(out["input"]["omega_bar"], s.omega_bar)
    assert same_bits(out["input"]["mu"], s.friction) and same_bits(out["input"]["xi"], s.bending_damping)


@pytest.mark.parametrize("field,value", [("friction", -1.0), ("contact_damping", 1.0),
                                         ("bore_radius", 0.45), ("spin", 4.0), ("mass", 0.0),
                                         ("bending_damping", float("nan"))])
def test_validation_message_is_the_cli_message(cli, tmp_path, field, value):
    vals = {k: getattr(wb.Scene(), k) for k in FIELDS}
    vals[field] = value
    f = tmp_path / "bad.toml"
    f.write_text(scene_toml(vals).replace("nan", "nan"))
    proc = cli.run("reference", "restitution", "--scene", f, check=False)
    assert proc.returncode == 2
    cli_message = proc.stderr.strip().removeprefix("whirlbench: ")
    with pytest.raises(wb.InvalidParameter) as e:
        wb.Scene(**vals)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == cli_message
    assert e.value.parameter == field


def test_initial_state_validated_and_settable():
    with pytest.raises(ValueError, match="initial.rho"):
        wb.Scene(initial=wb.InitialState(rho=0.7))
    s = wb.Scene(initial=wb.InitialState(rho=0.05, theta_dot=3.0))
    assert s.initial.rho == 0.05 and s.initial.theta_dot == 3.0
    s.friction = -2.0
    with pytest.raises(ValueError, match="friction"):
        s.validate()


def test_from_scaled_is_the_documented_si_scene():
    s = wb.Scene.from_scaled(mu=0.3, eta=0.2, xi=0.05, omega_bar=3.0, kappa=1e4, radius_ratio=5)
    assert same_bits(s.disk_radius, 5 * 0.1) and same_bits(s.bore_radius, 5 * 0.1 + 0.1)
    assert same_bits(s.contact_stiffness, 1e4 * 1.0 * 10.0 * 10.0)
    assert s.spin < 0 and abs(s.omega_bar - 3.0) < 1e-15 * 3  # round trip through r |omega|
    with pytest.raises(ValueError, match="'eta' = 1"):
        wb.Scene.from_scaled(eta=1.0)
