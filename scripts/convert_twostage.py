#!/usr/bin/env python3
"""Convert the NESC two-stage rocket's DAVE-ML models (AIAA S-119; check case Atmos_17)
into lvs tables, by evaluating the models themselves:

  missions/nesc/twostage/aero.csv         stability-axis forces, body moments, alpha-beta grid
  missions/nesc/twostage/mass_stage1.csv  stage 1 alone against its propellant fraction
  missions/nesc/twostage/mass_stage2.csv  stage 2 with the payload against its fraction

and print the motor and reference-centre numbers that go into missions/nesc/atmos_17.toml
(python/tests/test_convert_twostage.py checks that the file holds them).

Why a converter rather than a DAVE-ML reader in lvs: these three files use only 1-D
gridded tables and a few MathML operators, and lvs's own tables can hold the result
exactly where the flight needs it (see below); a reader would add an XML and MathML
interpreter to the simulator for one check case.

The evaluator covers the subset these files use: constants (initialValue), MathML
<apply> with plus, minus, times, divide, power, gt/lt/ge/le/eq and piecewise/otherwise,
and gridded tables with linear interpolation, held at the ends (extrapolate="neither").

Conversions (stated in the files' own terms):
  * Aerodynamics. CL (normal to the flight path, +up) and CD (along it) are written as
    they are, for an lvs stability-axis table (header `cd,cy,c_lift`): lvs takes them in
    stability axes with CY along body Y (the files call it the total force along body Y)
    and turns them into body axes at the flight's alpha, CA = CD cos(a) - CL sin(a),
    CN = CD sin(a) + CL cos(a). Moments are about the moment reference centre. The grid
    holds every DAVE-ML breakpoint, so along beta = 0 (this flight stays in the
    equatorial plane) the piecewise-linear CL(alpha) and CD(|alpha|) are reproduced
    exactly; off it, CD(total alpha) is interpolated bilinearly.
  * Positions. DAVE-ML stations are metres aft of the nose of the 35 m stack; lvs
    stations are metres forward of the stage-1 nozzle exit: x_lvs = 35 - x_vrs.
  * Mass. The model interpolates the *whole stack* linearly in the burning stage's fuel
    fraction. Stage 2 (with the 4,000 kg payload, which the files lump into it) is the
    stack after staging, so its table is the model's exactly. Stage 1's own properties
    are the full stack's minus stage 2 full (parallel-axis theorem), tabulated every 2 %
    of propellant, so that lvs's combination of the two reproduces the model at every
    node.
  * Propulsion. Thrust is constant while firing, with no pressure term, and
    mass flow = thrust / (Isp * 9.8066): the file's g0, slightly below the standard
    9.80665 that lvs uses, so the lvs Isp is scaled to give the same thrust and flow.

Usage (standard library only):
    python3 scripts/convert_twostage.py [folder with the .dml files] [output folder]
"""

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCE = ROOT / "missions" / "nesc" / "twostage" / "source"
OUT = ROOT / "missions" / "nesc" / "twostage"
DAVE = "{http://daveml.org/2010/DAVEML}"
MATHML = "{http://www.w3.org/1998/Math/MathML}"
LVS_G0 = 9.80665
STACK_LENGTH_M = 35.0
STAGE1_LENGTH_M = 25.0


def interp1(xs, ys, x):
    """Linear interpolation, held at the ends."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    for i in range(len(xs) - 1):
        if xs[i] <= x <= xs[i + 1]:
            s = (x - xs[i]) / (xs[i + 1] - xs[i])
            return ys[i] + s * (ys[i + 1] - ys[i])
    raise ValueError(x)


def numbers(text):
    return [float(v) for v in text.replace(",", " ").split()]


class Model:
    """One DAVE-ML file, evaluated for given inputs."""

    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.variables = {v.get("varID"): v for v in root.iter(DAVE + "variableDef")}
        self.breakpoints = {
            b.get("bpID"): numbers(b.find(DAVE + "bpVals").text)
            for b in root.iter(DAVE + "breakpointDef")
        }
        # Output variable -> (input variable, breakpoints, values).
        self.tables = {}
        for f in root.iter(DAVE + "function"):
            table = f.find(f"{DAVE}functionDefn/{DAVE}griddedTableDef")
            bp_refs = [b.get("bpID") for b in table.iter(DAVE + "bpRef")]
            if len(bp_refs) != 1:
                raise ValueError(f"{path}: only 1-D tables are handled, {f.get('name')} has {bp_refs}")
            independent = f.find(DAVE + "independentVarRef")
            if independent.get("extrapolate", "neither") != "neither":
                raise ValueError(f"{path}: {f.get('name')} extrapolates")
            values = numbers(table.find(DAVE + "dataTable").text)
            xs = self.breakpoints[bp_refs[0]]
            if len(values) != len(xs):
                raise ValueError(f"{path}: {f.get('name')} has {len(values)} values for {len(xs)} breakpoints")
            out = f.find(DAVE + "dependentVarRef").get("varID")
            self.tables[out] = (independent.get("varID"), xs, values)

    def evaluate(self, inputs):
        cache = dict(inputs)

        def value(var_id):
            if var_id in cache:
                return cache[var_id]
            if var_id in self.tables:
                x_id, xs, ys = self.tables[var_id]
                v = interp1(xs, ys, value(x_id))
            else:
                d = self.variables[var_id]
                calc = d.find(DAVE + "calculation")
                if calc is not None:
                    v = mathml(calc.find(MATHML + "math")[0], value)
                elif d.get("initialValue") is not None:
                    v = float(d.get("initialValue"))
                else:
                    raise KeyError(f"{var_id} is an input without a value")
            cache[var_id] = v
            return v

        return value


def mathml(node, value):
    tag = node.tag.replace(MATHML, "")
    if tag == "cn":
        return float(node.text)
    if tag == "ci":
        return value(node.text.strip())
    if tag == "piecewise":
        for piece in node.findall(MATHML + "piece"):
            result, condition = list(piece)
            if mathml(condition, value):
                return mathml(result, value)
        return mathml(list(node.find(MATHML + "otherwise"))[0], value)
    if tag == "apply":
        op, *args = list(node)
        op = op.tag.replace(MATHML, "")
        if op == "piecewise":
            return mathml(list(node)[0], value)
        a = [mathml(x, value) for x in args]
        if op == "plus":
            return sum(a)
        if op == "minus":
            return a[0] - a[1] if len(a) == 2 else -a[0]
        if op == "times":
            return math.prod(a)
        if op == "divide":
            return a[0] / a[1]
        if op == "power":
            return a[0] ** a[1]
        comparisons = {
            "gt": lambda x, y: x > y,
            "lt": lambda x, y: x < y,
            "ge": lambda x, y: x >= y,
            "le": lambda x, y: x <= y,
            "eq": lambda x, y: x == y,
        }
        if op in comparisons:
            return comparisons[op](a[0], a[1])
        raise ValueError(f"MathML operator {op} is not in the subset")
    raise ValueError(f"MathML element {tag} is not in the subset")


def axis_deg(model):
    """Every breakpoint of the model's tables and +-20 deg: the tables are linear between
    them (and held beyond +-10 deg for the forces), so lvs's interpolation on this grid
    reproduces every coefficient exactly along beta = 0."""
    nodes = {-20.0, 20.0}
    for _, xs, _ in model.tables.values():
        nodes.update(xs)
    return sorted(nodes)


def aero_rows(source):
    """Drag and lift in stability axes, side force along body y, moments in body axes,
    as the DAVE-ML model gives them (lvs turns the forces into body axes at the flight's
    own alpha)."""
    model = Model(source / "twostage_aero.dml")
    rows = []
    for mach in (0.0, 100.0):
        for alpha in axis_deg(model):
            for beta in axis_deg(model):
                v = model.evaluate({"alpha": alpha, "beta": beta})
                rows.append(
                    (mach, alpha, beta,
                     v("totalCoefficientOfDrag"),
                     v("aeroBodyForceCoefficient_Y"),
                     v("totalCoefficientOfLift"),
                     v("aeroBodyMomentCoefficient_Roll"),
                     v("aeroBodyMomentCoefficient_Pitch"),
                     v("aeroBodyMomentCoefficient_Yaw"))
                )
    refs = model.evaluate({"alpha": 0.0, "beta": 0.0})
    return rows, {"area_m2": refs("sref"), "length_m": refs("cbar"), "span_m": refs("bspan")}


def stack(model, staged, stg1_used, stg2_used):
    """Whole-stack mass, cg (lvs station) and inertias from the inertia model."""
    v = model.evaluate({"stagedFlag": staged, "stg1fuelUsed": stg1_used, "stg2fuelUsed": stg2_used})
    return {
        "mass": v("XMASS"),
        "x": STACK_LENGTH_M - v("vrsPositionOfCM_X"),
        "ixx": v("XIXX"),
        "iyy": v("XIYY"),
        "izz": v("XIZZ"),
        "mrc_x": STACK_LENGTH_M - v("vrsPositionOfMrc_X"),
    }


def mass_rows(source):
    model = Model(source / "twostage_inertia.dml")
    cap1 = model.evaluate({})("stg1maxFuel")
    cap2 = model.evaluate({})("stg2maxFuel")
    # Every 0.5 % of propellant, and every 0.1 % below 5 %, where the composition of the
    # two stages bends most (near empty the stack's centre of mass moves fastest).
    fractions = [i / 1000 for i in range(50)] + [i / 200 for i in range(10, 201)]
    # Stage 2 (with the payload) is the stack after staging: the model's own values.
    stage2 = []
    for f in fractions:
        s = stack(model, 1.0, cap1, (1 - f) * cap2)
        stage2.append((f, s["mass"], s["x"] - STAGE1_LENGTH_M, s["ixx"], s["iyy"], s["izz"]))
    full2 = stack(model, 1.0, cap1, 0.0)
    # Stage 1 alone: the full stack minus stage 2 full, by the parallel-axis theorem.
    stage1 = []
    for f in fractions:
        s = stack(model, 0.0, (1 - f) * cap1, 0.0)
        m1 = s["mass"] - full2["mass"]
        x1 = (s["mass"] * s["x"] - full2["mass"] * full2["x"]) / m1
        lateral = lambda total, two: (
            total - (two + full2["mass"] * (full2["x"] - s["x"]) ** 2) - m1 * (x1 - s["x"]) ** 2
        )
        stage1.append((f, m1, x1, s["ixx"] - full2["ixx"], lateral(s["iyy"], full2["iyy"]), lateral(s["izz"], full2["izz"])))
    refs = {
        "stage1_propellant_kg": cap1,
        "stage2_propellant_kg": cap2,
        "mrc_full_x_m": stack(model, 0.0, 0.0, 0.0)["mrc_x"],
        "mrc_staged_x_m": stack(model, 1.0, cap1, 0.0)["mrc_x"],
    }
    return stage1, stage2, refs, model


def motors(source, mass_refs):
    model = Model(source / "twostage_prop.dml")
    out = {}
    for stage, flags, propellant in ((1, (1.0, 0.0), mass_refs["stage1_propellant_kg"]),
                                     (2, (0.0, 1.0), mass_refs["stage2_propellant_kg"])):
        v = model.evaluate({"stg1firing": flags[0], "stg2firing": flags[1]})
        thrust = v("thrust")
        mdot = v("mdot")
        out[stage] = {
            "thrust_n": thrust,
            "isp_vac_s": thrust / (mdot * LVS_G0),
            "burn_time_s": propellant / mdot,
            "propellant_mass_kg": propellant,
        }
    return out


def write_csv(path, header, rows, source_note):
    with path.open("w") as f:
        f.write(f"# {source_note}, by scripts/convert_twostage.py\n")
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")


def main():
    source = Path(sys.argv[1]) if len(sys.argv) > 1 else SOURCE
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else OUT
    out.mkdir(parents=True, exist_ok=True)
    aero, aero_refs = aero_rows(source)
    write_csv(out / "aero.csv", ["mach", "alpha_deg", "beta_deg", "cd", "cy", "c_lift", "cl", "cm", "cln"],
              aero, "twostage_aero.dml (NESC Atmos_17): drag and lift in stability axes, CY along body y, "
              "moments about the moment reference centre")
    stage1, stage2, mass_refs, _ = mass_rows(source)
    header = ["propellant_fraction", "mass_kg", "x_cg_m", "ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2"]
    write_csv(out / "mass_stage1.csv", header, stage1,
              "twostage_inertia.dml: stage 1 alone (stack minus stage 2 full), x_cg from the stage-1 aft end")
    write_csv(out / "mass_stage2.csv", header, stage2,
              "twostage_inertia.dml: stage 2 with the payload (the stack after staging), x_cg from the stage-2 aft end")
    print("aero references:", aero_refs)
    print("moment reference centres (lvs stations, m):", mass_refs["mrc_full_x_m"], mass_refs["mrc_staged_x_m"])
    for stage, m in motors(source, mass_refs).items():
        print(f"stage {stage} motor:", m)
    print("stage gross masses (kg):", stage1[-1][1], stage2[-1][1])


if __name__ == "__main__":
    main()
