#!/usr/bin/env python3
"""Our case and post-processing for the DualSPHysics peer run (standard library only; see README.md).

  dsph_case.py fill TEMPLATE OUT.xml DP [KEY=VALUE ...]   write the GenCase input for one particle spacing
  dsph_case.py check CASE_All.vtk DP                      count particles per block and check the lattice
  dsph_case.py post STATS.csv RUN.out GENCASE.log OUTDIR REFDIR
                                                          trajectory.csv, penetration.csv, summary.json
  dsph_case.py post54 OUTFOLDER RUN.out GENCASE.log OUTDIR REFDIR [WALL_S]
                                                          the same from DualSPHysics 5.4's own floating output

post (DualSPHysics 5.0): the cylinder centre is taken as the mean position of the floating particles
(PartVTK -savestatscsv with only the floating type), shifted so that it starts at the prescribed centre
(0.5, 0.355); for a rigid body the particle centroid moves exactly as the centre of mass does.

post54 (DualSPHysics 5.4): the solver itself writes the body's centre, velocity and fluid force at every
saved part to OUTFOLDER/data/PartFloatInfo.ibi4, so no PartVTK pass is needed; read_float_info decodes it.
"""
import csv
import json
import math
import os
import re
import struct
import sys

R = 0.055          # cylinder radius (m)
YC0 = 0.355        # initial centre height (m)
SWL = 0.3          # still-water level (m)


def fill(template, out, dp, extra):
    dp = float(dp)
    vals = dict(
        DP=dp,
        LATMIN=-3.5 * dp,              # lattice = LATMIN + i*dp: particles at cell centres (k+1/2)dp
        XMAX=1.0 + 4.0 * dp,
        ZMAX=0.9 + 1.0 * dp,
        Q=dp / 2,                      # box corners on the first and last particle of each block
        FLUIDW=1.0 - dp,
        FLUIDH=SWL - dp,
        WALLX0=-2.5 * dp,
        WALLX1=1.0 + dp / 2,
        WALLS=2.0 * dp,
        FLOORW=1.0 + 5.0 * dp,
        WALLH=0.9 - dp,
        COEFSOUND=20, STEPALG=2, VISCOTREAT=1, VISCO=0.01, TMAX=0.13, TOUT=0.001,
    )
    vals["CYLPOINTS"] = cylinder_points(dp)
    for kv in extra:
        k, v = kv.split("=", 1)
        vals[k] = v
    s = open(template).read()
    for k, v in vals.items():
        s = s.replace("@%s@" % k, ("%.10g" % v) if isinstance(v, float) else str(v))
    s = s.replace("@NAME@", "NAME")
    left = re.findall(r"@[A-Z0-9]+@", s)
    if left:
        sys.exit("unfilled placeholders: %s" % left)
    open(out, "w").write(s)


def cylinder_points(dp, xc=0.5, zc=YC0):
    """Lattice points (cell centres (k+1/2)dp) whose centre lies within R of the axis.
    GenCase's own drawcylinder snaps the circle to the lattice with a half-cell rounding bias when the
    centre lies between lattice points, so the body's particles are listed explicitly instead."""
    n = int(R / dp) + 2
    i0 = round(xc / dp - 0.5)
    k0 = round(zc / dp - 0.5)
    out = []
    for i in range(i0 - n, i0 + n + 1):
        for k in range(k0 - n, k0 + n + 1):
            x = (i + 0.5) * dp
            z = (k + 0.5) * dp
            if (x - xc) ** 2 + (z - zc) ** 2 <= R * R * (1 + 1e-9):
                out.append('                        <point x="%.10g" y="0" z="%.10g" />' % (x, z))
    return "\n".join(out)


def read_vtk_points(path):
    b = open(path, "rb").read()
    m = re.search(rb"POINTS (\d+) float\n", b)
    n = int(m.group(1))
    p = struct.unpack(">%df" % (3 * n), b[m.end():m.end() + 12 * n])
    return [(p[3 * k], p[3 * k + 2]) for k in range(n)]


def check(vtk, dp):
    """Counts the particles of each block (begin/count from GenCase's Case.xml) and checks the lattice."""
    dp = float(dp)
    pts = read_vtk_points(vtk)
    xml = open(os.path.join(os.path.dirname(vtk), "Case.xml")).read()
    def block(tag):
        m = re.search(r'<%s mk[^>]*begin="(\d+)" count="(\d+)"' % tag, xml)
        b, n = int(m.group(1)), int(m.group(2))
        return pts[b:b + n]
    fx, ft, fl = block("fixed"), block("floating"), block("fluid")
    nft = len(ft)
    cx = sum(p[0] for p in ft) / nft
    cz = sum(p[1] for p in ft) / nft
    rmax = max(math.hypot(p[0] - 0.5, p[1] - YC0) for p in ft)
    nfl_expect = round(1.0 / dp) * round(SWL / dp)
    nfx_expect = 3 * (round(1.0 / dp) + 6) + 6 * round(0.9 / dp)
    ncyl_expect = len(cylinder_points(dp).splitlines())
    ext = lambda q: "x %.5f..%.5f z %.5f..%.5f" % (min(p[0] for p in q), max(p[0] for p in q),
                                                   min(p[1] for p in q), max(p[1] for p in q))
    print("fixed %d (expected %d) floating %d (expected %d) fluid %d (expected %d)"
          % (len(fx), nfx_expect, nft, ncyl_expect, len(fl), nfl_expect))
    print("floating centroid (%.7f, %.7f), outermost particle centre at r = %.5f, particle area/(pi R^2) = %.4f"
          % (cx, cz, rmax, nft * dp * dp / (math.pi * R * R)))
    print("fluid " + ext(fl) + "; walls " + ext(fx))
    ok = (len(fl) == nfl_expect and len(fx) == nfx_expect and nft == ncyl_expect
          and abs(cx - 0.5) < 1e-6 and abs(cz - YC0) < 1e-6)
    if not ok:
        sys.exit("case check failed")


def interp(ts, ys, t):
    if t <= ts[0]:
        return ys[0]
    for i in range(1, len(ts)):
        if t <= ts[i]:
            a = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
            return ys[i - 1] + a * (ys[i] - ys[i - 1])
    return None


def read_ref(path):
    ts, hs = [], []
    for row in csv.reader(l for l in open(path) if not l.startswith("#")):
        if row[0] == "t_star":
            continue
        ts.append(float(row[2]))
        hs.append(float(row[3]))
    return ts, hs


# ---- DualSPHysics 5.4: its binary container (JBinaryData) and the floating-body file in it ----------------
#
# Layout read from DualSPHysics' JBinaryData.cpp (SaveFileData/WriteItem/InItemBase/InArrayBase/InValue) and
# JPartFloatInfoBi4.cpp (what the solver puts in it); nothing here is their code.
#   file   = 64-byte head (char titu[60] "#FileJBD <code>" blank-padded, '\n' at 58; byte byteorder
#            (0 little, 1 big endian; +10 when si64); byte si64; 2 unused) then items up to the end of the file.
#   item   = uint size_of_def, def, [values], arrays, sub-items
#   def    = str "\nITEM\n", str name, bool hide, bool hidevalues, str fmtfloat, str fmtdouble,
#            uint narrays, uint nitems, uint size_of_values (0: no values block)
#   values = str "\nVALUES", uint n, n x (str name, int type, value)
#   array  = uint size_of_def, str "\nARRAY", str name, bool hide, int type, count, size_in_bytes, data
#            (count and size are uint, or ullong in a si64 file; a text array holds count strings)
#   str is uint length + bytes; bool is a 4-byte int; triples are 3 packed scalars.
# An .ibi4 list file (PartFloatInfo.ibi4) is the head item "JPartFloatInfoBi4" then one item appended per
# saved part, so it is read as a sequence of top-level items, not as one root.

_JBD_TYPES = {  # JBinaryDataDef::TpData -> struct code, number of scalars
    2: ("i", 1), 3: ("b", 1), 4: ("B", 1), 5: ("h", 1), 6: ("H", 1), 7: ("i", 1), 8: ("I", 1),
    9: ("q", 1), 10: ("Q", 1), 11: ("f", 1), 12: ("d", 1),
    20: ("i", 3), 21: ("I", 3), 22: ("f", 3), 23: ("d", 3),
}


class _Jbd:
    """A cursor over a JBinaryData file's bytes (byte order and 32/64-bit sizes from its head)."""

    def __init__(self, data, pos, endian, si64):
        self.b, self.p, self.e, self.si64 = data, pos, endian, si64

    def scalars(self, code, n):
        f = struct.Struct(self.e + code * n)
        v = f.unpack_from(self.b, self.p)
        self.p += f.size
        return v

    def uint(self):
        return self.scalars("I", 1)[0]

    def size(self):
        return self.scalars("Q" if self.si64 else "I", 1)[0]

    def text(self):
        n = self.uint()
        v = self.b[self.p:self.p + n].decode("latin-1")
        self.p += n
        return v

    def value(self, tp):
        if tp == 1:
            return self.text()
        code, n = _JBD_TYPES[tp]
        v = self.scalars(code, n)
        return (v[0] != 0 if tp == 2 else v[0]) if n == 1 else v

    def array(self):
        self.uint()                                  # size of the definition: the fields follow anyway
        if self.text() != "\nARRAY":
            raise ValueError("JBinaryData: array code expected at byte %d" % self.p)
        name = self.text()
        self.scalars("i", 1)                         # hide flag
        tp = self.scalars("i", 1)[0]
        count, nbytes = self.size(), self.size()
        end = self.p + nbytes
        if tp == 1:
            data = [self.text() for _ in range(count)]
        else:
            code, n = _JBD_TYPES[tp]
            flat = struct.unpack_from("%s%d%s" % (self.e, count * n, code), self.b, self.p)
            data = list(flat) if n == 1 else [flat[k:k + n] for k in range(0, len(flat), n)]
        self.p = end
        return name, data

    def item(self):
        self.uint()
        if self.text() != "\nITEM\n":
            raise ValueError("JBinaryData: item code expected at byte %d" % self.p)
        it = {"name": self.text(), "values": {}, "arrays": {}, "items": []}
        self.scalars("i", 2)                         # hide, hidevalues
        self.text(), self.text()                     # printf formats of the XML export
        narrays, nitems, svalues = self.scalars("I", 3)
        if svalues:
            if self.text() != "\nVALUES":
                raise ValueError("JBinaryData: values code expected at byte %d" % self.p)
            for _ in range(self.uint()):
                name = self.text()
                it["values"][name] = self.value(self.scalars("i", 1)[0])
        for _ in range(narrays):
            k, v = self.array()
            it["arrays"][k] = v
        it["items"] = [self.item() for _ in range(nitems)]
        return it


def read_jbd(path):
    """All top-level items of a JBinaryData file (.bi4, .ibi4), each a dict with name, values (name ->
    scalar, triple or text), arrays (name -> list) and items (sub-items)."""
    b = open(path, "rb").read()
    if len(b) < 64 or not b.startswith(b"#FileJBD "):
        raise ValueError("%s: not a JBinaryData file" % path)
    order, si64 = b[60], b[61]
    if si64:
        order -= 10
    cur = _Jbd(b, 64, ">" if order == 1 else "<", bool(si64))
    items = []
    while cur.p < len(b):
        items.append(cur.item())
    return items


def read_float_info(path, body=0):
    """The floating body's state at every part DualSPHysics 5.4 saved, from data/PartFloatInfo.ibi4:
    (head, rows), head the body's constants (mk, begin, count, mass, massp, radius, format version), rows
    dicts with part, t, step, center (x, y, z), vel, fluforce (the fluid's force on the body, N).
    A part item holds one state (values TimeStep, Step) or several (a Count and arrays TimeStep, Step),
    the floating arrays then being [state][body]."""
    items = read_jbd(path)
    hv, ha = items[0]["values"], items[0]["arrays"]
    if hv.get("FormatVer", 0) < 230729:
        raise ValueError("%s: format %s older than the 5.4 layout (230729)" % (path, hv.get("FormatVer")))
    nft = hv["FtCount"]
    head = dict(format=hv["FormatVer"], app=hv.get("AppName", ""), bodies=nft,
                mk=hv["MkBoundFirst"] + ha["MkBound"][body], begin=ha["Beginp"][body],
                count=ha["Countp"][body], mass=ha["Mass"][body], massp=ha["Massp"][body],
                radius=ha["Radius"][body])
    rows = []
    for it in items[1:]:
        v, a = it["values"], it["arrays"]
        n = v.get("Count", 1)
        ts = a["TimeStep"] if "TimeStep" in a else [v["TimeStep"]]
        steps = a["Step"] if "Step" in a else [v["Step"]]
        for k in range(n):
            j = k * nft + body
            rows.append(dict(part=v["Cpart"], t=ts[k], step=steps[k], center=a["center"][j],
                             vel=a["fvel"][j], fluforce=a["fluforcelin"][j]))
    return head, rows


def floating_centroid(partfile, begin, count):
    """Mean (x, z) of the floating particles (ids begin..begin+count-1) in one Part_NNNN.bi4 of the solver."""
    it = read_jbd(partfile)[0]
    a = (it["items"][0] if it["items"] else it)["arrays"]
    pos = a["Posd"] if "Posd" in a else a["Pos"]
    sel = [q for i, q in zip(a["Idp"], pos) if begin <= i < begin + count]
    return sum(q[0] for q in sel) / len(sel), sum(q[2] for q in sel) / len(sel)


def _summary_refs(summ, t, pen, refdir):
    """Penetration at the compared times and RMS differences from the references (shared by post, post54)."""
    for tq in (0.03, 0.06, 0.09, 0.12):
        v = interp(t, pen, tq)
        summ["penetration_%.2f_s_m" % tq] = None if v is None else round(v, 5)
    for name, fn in (("bem", "sun_faltinsen_2006_bem_rho500_penetration.csv"),
                     ("experiment", "greenhow_lin_1983_rho500_penetration.csv")):
        p = os.path.join(refdir, fn)
        if not os.path.exists(p):
            continue
        rt, rh = read_ref(p)
        d = [(interp(t, pen, a) - b) for a, b in zip(rt, rh) if a <= 0.12 + 1e-9 and a <= t[-1]]
        if d:
            summ["rms_vs_%s_to_0.12_s_m" % name] = round(math.sqrt(sum(x * x for x in d) / len(d)), 5)
            summ["n_points_%s" % name] = len(d)
    summ["t_last_s"] = t[-1]


def post54(outfolder, runout, gencase_log, outdir, refdir, wall=None):
    """Reduces a DualSPHysics 5.4 run: the body's centre from OUTFOLDER/data/PartFloatInfo.ibi4 (the solver's
    own rigid-body state, not a particle average, so no shift to the prescribed start is applied: it is
    checked instead). wall: the solver's wall time in s when the caller measured it; otherwise Run.out's."""
    head, rows = read_float_info(os.path.join(outfolder, "data", "PartFloatInfo.ibi4"))
    t = [r["t"] for r in rows]
    xc = [r["center"][0] for r in rows]
    yc = [r["center"][2] for r in rows]              # the case is in the x-z plane: z is our y
    pen = [SWL - (y - R) for y in yc]
    # the reader is wrong, or the case is, if the body does not start where it was put, or does not sink
    if abs(t[0]) > 1e-12 or abs(xc[0] - 0.5) > 1e-9 or abs(yc[0] - YC0) > 1e-9:
        sys.exit("PartFloatInfo: first state t=%g centre (%g, %g), expected t=0 at (0.5, %g)"
                 % (t[0], xc[0], yc[0], YC0))
    if not (abs(pen[0]) < 1e-9 and pen[-1] > pen[0] and all(b >= a for a, b in zip(pen[:20], pen[1:20]))):
        sys.exit("PartFloatInfo: the penetration does not start at 0 and grow")
    os.makedirs(outdir, exist_ok=True)
    with open(os.path.join(outdir, "trajectory.csv"), "w") as f:
        f.write("t_s,x_c_m,y_c_m,v_y_m_s,fluforce_y_N\n")
        for r, x, y in zip(rows, xc, yc):
            f.write("%.9f,%.7f,%.7f,%.5f,%.4f\n" % (r["t"], x, y, r["vel"][2], r["fluforce"][2]))
    with open(os.path.join(outdir, "penetration.csv"), "w") as f:
        f.write("t_s,penetration_m\n")
        for a, b in zip(t, pen):
            f.write("%.9f,%.7f\n" % (a, b))
    summ = dict(floating_mass_kg=head["mass"], floating_particles=head["count"], float_info_format=head["format"])
    # Run.out's closing block ("Particles of simulation (initial): 3,954", "Total Runtime....: 126.67 sec.",
    # "Steps of simulation....: 2,762"): 5.4 pads the labels with dots and groups digits with commas
    ro = open(runout, errors="replace").read()
    num = lambda v: v.replace(",", "")
    for key, pat, conv in (("particles", r"Particles of simulation \(initial\)\.*: ([0-9,]+)", int),
                           ("steps", r"Steps of simulation\.*: ([0-9,]+)", int),
                           ("solver_total_runtime_s", r"Total Runtime\.*: ([0-9.]+) sec", float),
                           ("solver_simulation_runtime_s", r"Simulation Runtime\.*: ([0-9.]+) sec", float),
                           ("version", r"^DualSPHysics\S* v([0-9.]+)", str),
                           ("run_mode", r'RunMode="([^"]*)"', str)):
        mm = re.search(pat, ro, re.M)
        if mm:
            summ[key] = conv(num(mm.group(1))) if conv is not str else mm.group(1)
    m = re.search(r"Total particles: ([0-9,]+) \(bound=([0-9,]+) \(fx=([0-9,]+) mv=([0-9,]+) ft=([0-9,]+)\) "
                  r"fluid=([0-9,]+)\)", ro)
    if m:
        summ.update(particles_fixed=int(num(m.group(3))), particles_floating=int(num(m.group(5))),
                    particles_fluid=int(num(m.group(6))))
    runcsv = os.path.join(os.path.dirname(runout), "Run.csv")
    if os.path.exists(runcsv):                       # "#RunName;..." header then one row, ';' separated
        rows_csv = [l.rstrip("\n").lstrip("#").split(";") for l in open(runcsv) if l.strip()]
        r = dict(zip(rows_csv[0], rows_csv[1]))
        summ["configuration"] = r.get("Configuration")
        summ["physical_time_s"] = float(num(r.get("PhysicalTime", "nan")))
        summ["particles_out"] = int(num(r.get("PartsOut", "0")))
    if "steps" not in summ:
        summ["steps"] = rows[-1]["step"]             # the step count of the last saved part
    gl = open(gencase_log, errors="replace").read() if os.path.exists(gencase_log) else ""
    m = re.search(r"Speed of sound: ([0-9.]+) \(", gl)
    if m:
        summ["speed_of_sound_m_s"] = float(m.group(1))
    m = re.search(r"GenCase v([0-9.]+)", gl)         # the case builder's version may differ from the solver's
    if m:
        summ["gencase_version"] = m.group(1)
    # The body's particles are not moved by the imposed initial velocity in the first step (their own
    # velocity is still 0 then) while the centre is, so they sit a constant ~2.955 m/s x DtIni above the
    # centre for the rest of the run; the fluid sees the particles. Measured on the last saved part.
    last = os.path.join(outfolder, "data", "Part_%04d.bi4" % rows[-1]["part"])
    if os.path.exists(last):
        cx, cz = floating_centroid(last, head["begin"], head["count"])
        summ["particles_centroid_minus_centre_y_m"] = round(cz - yc[-1], 7)
    _summary_refs(summ, t, pen, refdir)
    summ["wall_time_s"] = float(wall) if wall is not None else summ.get("solver_total_runtime_s")
    # the key names scripts/error_vs_time.py reads
    summ["rms_bem_m"] = summ.get("rms_vs_bem_to_0.12_s_m")
    summ["rms_exp_m"] = summ.get("rms_vs_experiment_to_0.12_s_m")
    return summ


def post(stats, runout, gencase_log, outdir, refdir):
    # PartVTK -savestatscsv: ';' separated; the header line starts "Part;Time [s];Count;Pos_Xmin [m];..."
    lines = [l.strip() for l in open(stats) if l.strip()]
    hdr_i = next(i for i, l in enumerate(lines) if l.startswith("Part;Time"))
    hdr = [h.strip() for h in lines[hdr_i].split(";")]
    it, ix, iz = hdr.index("Time [s]"), hdr.index("Pos_Xmean [m]"), hdr.index("Pos_Zmean [m]")
    iv = hdr.index("Vel_Zmean [m/s]") if "Vel_Zmean [m/s]" in hdr else None
    t, xc, zc, vz = [], [], [], []
    for l in lines[hdr_i + 1:]:
        f = l.split(";")
        try:
            t.append(float(f[it])); xc.append(float(f[ix])); zc.append(float(f[iz]))
            vz.append(float(f[iv]) if iv is not None else float("nan"))
        except (ValueError, IndexError):
            continue
    z0 = zc[0]
    yc = [YC0 + (z - z0) for z in zc]          # exact initial centre, then the particle-centroid motion
    pen = [SWL - (y - R) for y in yc]
    with open(os.path.join(outdir, "trajectory.csv"), "w") as f:
        f.write("t_s,x_c_m,y_c_m,v_y_m_s\n")
        for a, b, c, d in zip(t, xc, yc, vz):
            f.write("%.6f,%.7f,%.7f,%.5f\n" % (a, b, c, d))
    with open(os.path.join(outdir, "penetration.csv"), "w") as f:
        f.write("t_s,penetration_m\n")
        for a, b in zip(t, pen):
            f.write("%.6f,%.7f\n" % (a, b))
    summ = {}
    ro = open(runout, errors="replace").read()
    m = re.search(r"Total particles: (\d+) \(bound=(\d+) \(fx=(\d+) mv=(\d+) ft=(\d+)\) fluid=(\d+)\)", ro)
    if m:
        summ.update(particles=int(m.group(1)), particles_fixed=int(m.group(3)),
                    particles_floating=int(m.group(5)), particles_fluid=int(m.group(6)))
    runcsv = os.path.join(os.path.dirname(runout), "Run.csv")
    if os.path.exists(runcsv):
        rows = [l.rstrip("\n").split(";") for l in open(runcsv) if l.strip()]
        r = dict(zip(rows[0], rows[1]))
        summ["steps"] = int(r["Steps"])
        summ["solver_simulation_runtime_s"] = float(r["TSimul"])
        summ["solver_total_runtime_s"] = float(r["TTotal"])
        summ["physical_time_s"] = float(r["PhysicalTime"])
        summ["particles_out"] = int(r["PartsOut"])
        summ["configuration"] = r["Configuration"]
        summ["run_mode"] = r["RunMode"]
        summ["version"] = r["Rcode-VersionInfo"]
    m = re.search(r"Speed of sound: ([0-9.]+) \(", open(gencase_log).read()) if os.path.exists(gencase_log) else None
    if m:
        summ["speed_of_sound_m_s"] = float(m.group(1))
    _summary_refs(summ, t, pen, refdir)
    return summ


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "fill":
        fill(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
    elif cmd == "check":
        check(sys.argv[2], sys.argv[3])
    elif cmd in ("post", "post54"):
        s = post(*sys.argv[2:7]) if cmd == "post" else post54(*sys.argv[2:8])
        old = {}
        sp = os.path.join(sys.argv[5], "summary.json")
        if os.path.exists(sp):
            old = json.load(open(sp))
        old.update(s)
        json.dump(old, open(sp, "w"), indent=2)
        print(json.dumps(old, indent=2))
    else:
        sys.exit(__doc__)
