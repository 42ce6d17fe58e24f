"""The DAVE-ML converter for NESC case Atmos_17 (scripts/convert_twostage.py): its committed
output is what it writes, the mission file holds the numbers it derives, and its
aerodynamic conventions agree with an outside tool (NESC sim_06's own force history)."""

import csv
import math
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import convert_twostage as conv  # noqa: E402

TWOSTAGE = ROOT / "missions" / "nesc" / "twostage"


def test_regress_committed_tables_are_the_converters_output(tmp_path):
    subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "convert_twostage.py"), str(TWOSTAGE / "source"), str(tmp_path)],
        check=True,
        capture_output=True,
    )
    for name in ("aero.csv", "mass_stage1.csv", "mass_stage2.csv"):
        assert (tmp_path / name).read_bytes() == (TWOSTAGE / name).read_bytes(), name


def test_mission_file_holds_the_converted_numbers():
    mission = tomllib.loads((ROOT / "missions" / "nesc" / "atmos_17.toml").read_text())
    stage1, stage2, refs, _ = conv.mass_rows(TWOSTAGE / "source")
    motors = conv.motors(TWOSTAGE / "source", refs)
    for k, stage in enumerate(mission["vehicle"]["stage"]):
        m = motors[k + 1]
        assert stage["motor"]["isp_vac_s"] == m["isp_vac_s"]
        assert stage["motor"]["burn_time_s"] == m["burn_time_s"]
        assert stage["motor"]["propellant_mass_kg"] == m["propellant_mass_kg"]
        # Thrust and flow as the DAVE-ML model: 17 MN / 5 MN, flow = F / (Isp * 9.8066).
        assert math.isclose(m["isp_vac_s"] * conv.LVS_G0 * m["propellant_mass_kg"] / m["burn_time_s"], m["thrust_n"], rel_tol=1e-12)
        assert stage["gross_mass_kg"] == [stage1, stage2][k][-1][1]
        assert stage["aero"]["moment_reference_x_m"] == [refs["mrc_full_x_m"], refs["mrc_staged_x_m"]][k]
    assert motors[1]["thrust_n"] == 17e6 and motors[2]["thrust_n"] == 5e6


def test_stage_tables_combine_to_the_models_stack():
    """Stage 1 alone plus stage 2 full (parallel-axis theorem) is the model's stack at every
    node, and within 0.01 % between nodes."""
    stage1, stage2, refs, model = conv.mass_rows(TWOSTAGE / "source")
    s2 = stage2[-1]
    for k, row in enumerate(stage1):
        for f in (row[0], None if k + 1 == len(stage1) else 0.5 * (row[0] + stage1[k + 1][0])):
            if f is None:
                continue
            lo = max(i for i, r in enumerate(stage1) if r[0] <= f)
            hi = min(lo + 1, len(stage1) - 1)
            s = 0.0 if hi == lo else (f - stage1[lo][0]) / (stage1[hi][0] - stage1[lo][0])
            s1 = [a + s * (b - a) for a, b in zip(stage1[lo], stage1[hi])]
            mass = s1[1] + s2[1]
            x = (s1[1] * s1[2] + s2[1] * (s2[2] + conv.STAGE1_LENGTH_M)) / mass
            iyy = s1[4] + s1[1] * (s1[2] - x) ** 2 + s2[4] + s2[1] * (s2[2] + conv.STAGE1_LENGTH_M - x) ** 2
            model_stack = conv.stack(model, 0.0, (1 - f) * refs["stage1_propellant_kg"], 0.0)
            tol = 1e-9 if f == row[0] else 1e-4
            assert math.isclose(mass, model_stack["mass"], rel_tol=1e-12)
            assert math.isclose(x, model_stack["x"], rel_tol=tol)
            assert math.isclose(iyy, model_stack["iyy"], rel_tol=tol), (f, iyy, model_stack["iyy"])


def _read_csv(path):
    """Rows of a CSV whose comment lines start with '#'."""
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    return list(csv.DictReader(lines))


def _dcm_body_from_ned(yaw, pitch, roll):
    cy, sy, cp, sp, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
    return [
        [cp * cy, cp * sy, -sp],
        [sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp],
        [cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp],
    ]


def test_val_body_axis_coefficients_match_sim06_up_to_its_reference_area():
    """sim_06's aerodynamic forces, divided by its dynamic pressure and the model's 7 m^2,
    are the converted table's coefficients at sim_06's own angle of attack times
    pi (1.5 m)^2 / 7 m^2 = 1.00980, to 2e-5: same conventions (alpha, stability-axis lift
    and drag, body-axis forces), but sim_06 used the 3 m body's frontal area as the
    reference."""
    rows = _read_csv(ROOT / "tests" / "fixtures" / "nesc" / "atmos_17" / "sim_06.csv")
    aero = [r for r in _read_csv(TWOSTAGE / "aero.csv") if float(r["mach"]) == 0.0 and float(r["beta_deg"]) == 0.0]
    alphas = [float(r["alpha_deg"]) for r in aero]
    ratio = math.pi * 1.5**2 / 7.0
    checked = 0
    for r in rows:
        t = float(r["t_s"])
        if not 1.0 <= t <= 30.0:
            continue
        c = _dcm_body_from_ned(*(math.radians(float(r[k])) for k in ("yaw_deg", "pitch_deg", "roll_deg")))
        v = [float(r[k]) for k in ("v_north_mps", "v_east_mps", "v_down_mps")]
        u, _, w = (sum(c[i][j] * v[j] for j in range(3)) for i in range(3))
        alpha = math.degrees(math.atan2(w, u))
        if abs(alpha) < 1.0:
            continue  # the normal force is too small there to tell a ratio
        q = float(r["qbar_pa"])
        cn_ref = -float(r["aero_fz_n"]) / (q * 7.0)
        ca_ref = -float(r["aero_fx_n"]) / (q * 7.0)
        # The table's stability-axis drag and lift, turned into body axes as lvs does.
        cd = conv.interp1(alphas, [float(a["cd"]) for a in aero], alpha)
        c_lift = conv.interp1(alphas, [float(a["c_lift"]) for a in aero], alpha)
        a = math.radians(alpha)
        ca = cd * math.cos(a) - c_lift * math.sin(a)
        cn = cd * math.sin(a) + c_lift * math.cos(a)
        assert math.isclose(cn_ref / cn, ratio, rel_tol=2e-5), (t, alpha, cn_ref / cn)
        assert math.isclose(ca_ref / ca, ratio, rel_tol=2e-5), (t, alpha, ca_ref / ca)
        checked += 1
    assert checked > 100, checked


def test_val_sim06_moment_holds_half_the_inertia_rate_term():
    """sim_06's reported pitching moment is the model's aerodynamic moment about the centre
    of mass (its own forces, the converted Cm with its reference area, the model's moment
    arm) plus a term k (-dIyy/dt) q with k = 1/2: the extra moment over the pitch rate is
    constant, not proportional to the dynamic pressure. lvs reproduces it with
    [dynamics] inertia_rate_factor = 0.5 (verify case atmos_17_sim06)."""
    rows = _read_csv(ROOT / "tests" / "fixtures" / "nesc" / "atmos_17" / "sim_06.csv")
    aero = [r for r in _read_csv(TWOSTAGE / "aero.csv") if float(r["mach"]) == 0.0 and float(r["beta_deg"]) == 0.0]
    alphas = [float(a["alpha_deg"]) for a in aero]
    _, _, refs, model = conv.mass_rows(TWOSTAGE / "source")
    motor = conv.motors(TWOSTAGE / "source", refs)[1]
    mdot = motor["propellant_mass_kg"] / motor["burn_time_s"]
    full = conv.stack(model, 0.0, 0.0, 0.0)
    empty = conv.stack(model, 0.0, refs["stage1_propellant_kg"], 0.0)
    iyy_rate = (empty["iyy"] - full["iyy"]) / motor["burn_time_s"]  # kg m^2/s, negative
    area = math.pi * 1.5**2
    ratios = []
    for r in rows:
        t = float(r["t_s"])
        q_rad = math.radians(float(r["q_deg_s"]))
        # Where the pitch rate is at least 0.3 deg/s, so that the ratio is resolved.
        if not 3.0 <= t <= 35.0 or abs(math.degrees(q_rad)) < 0.3:
            continue
        c = _dcm_body_from_ned(*(math.radians(float(r[k])) for k in ("yaw_deg", "pitch_deg", "roll_deg")))
        v = [float(r[k]) for k in ("v_north_mps", "v_east_mps", "v_down_mps")]
        u, _, w = (sum(c[i][j] * v[j] for j in range(3)) for i in range(3))
        alpha = math.degrees(math.atan2(w, u))
        s = conv.stack(model, 0.0, mdot * t, 0.0)
        # r_mrc - r_cg along body x (lvs stations, forward): M_y = -(r_mrc - r_cg) F_z.
        arm = s["mrc_x"] - s["x"]
        cm = conv.interp1(alphas, [float(a["cm"]) for a in aero], alpha)
        model_moment = float(r["qbar_pa"]) * area * 3.0 * cm - arm * float(r["aero_fz_n"])
        ratios.append((float(r["aero_my_nm"]) - model_moment) / q_rad / -iyy_rate)
    assert len(ratios) > 200, len(ratios)
    mean = sum(ratios) / len(ratios)
    assert math.isclose(mean, 0.5, rel_tol=0.02), mean
    assert all(abs(k - 0.5) < 0.05 for k in ratios), (min(ratios), max(ratios))
