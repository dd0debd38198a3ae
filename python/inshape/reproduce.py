"""The paper, reproduced: `python3 -m inshape.reproduce --out report` writes report/index.html with
every figure of Vaughan & Singhose (Figs. 1-15, Table I) recomputed by inshape, each with the
paper's claim and the number we measure. `make demo` runs this."""
from __future__ import annotations

import argparse
import html
import io
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import inshape  # noqa: E402
from inshape import plots  # noqa: E402
from inshape._files import write_file  # noqa: E402

V, L = 0.35, 5.0  # the paper's industrial crane (Section III)
CRANE = inshape.CraneParameters(cable_length=L, max_velocity=V)
MODE = inshape.pendulum_mode(CRANE)
TAU = MODE.period
RAMPS = np.linspace(0, 3, 31)


class Report:
    def __init__(self, out):
        self.out = out
        self.sections = []
        os.makedirs(os.path.join(out, "figures"), exist_ok=True)

    def figure(self, name, fig, title, claims, text=""):
        path = os.path.join("figures", name + ".png")
        fig.tight_layout()
        png = io.BytesIO()  # then through write_file: no half-written figure, nothing planted followed
        fig.savefig(png, format="png", dpi=110)
        write_file(os.path.join(self.out, path), png.getvalue())
        plt.close(fig)
        self.sections.append((title, path, claims, text))

    def table(self, title, html_table, claims, text=""):
        self.sections.append((title, None, claims, text + html_table))

    def write(self, elapsed):
        parts = ["<!doctype html><html><head><meta charset='utf-8'><title>inshape: the paper, reproduced</title>",
                 "<style>body{font-family:sans-serif;max-width:1000px;margin:auto;padding:1em;line-height:1.4}"
                 "img{max-width:100%;border:1px solid #ddd}table{border-collapse:collapse}"
                 "td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}"
                 ".claim{background:#f4f7fb;border-left:4px solid #4a78b5;padding:4px 10px;margin:6px 0}"
                 ".ok{color:#1a7f37;font-weight:bold}.no{color:#b42318;font-weight:bold}</style></head><body>",
                 "<h1>Input shapers for reducing overshoot in human-operated flexible systems &mdash; reproduced</h1>",
                 f"<p>Every figure of Vaughan &amp; Singhose recomputed with <b>inshape</b>: exact crane simulations "
                 f"(5 m cable, f = {MODE.frequency_hz:.4f} Hz, tau = {TAU:.3f} s, Vmax = {V} m/s, stop-now at 30 s), "
                 f"certified shaper designs. Each claim of the paper is followed by what we measure; "
                 f"<span class='ok'>holds</span> or <span class='no'>differs</span> says whether our number "
                 f"supports it. Generated in {elapsed:.1f} s.</p>"]
        for title, path, claims, text in self.sections:
            parts.append(f"<h2>{html.escape(title)}</h2>")
            if text:
                parts.append(f"<p>{text}</p>")
            if path:
                parts.append(f"<img src='{path}' alt='{html.escape(title)}'>")
            for paper, measured, holds in claims:
                mark = "<span class='ok'>holds</span>" if holds else "<span class='no'>differs</span>"
                parts.append(f"<div class='claim'><b>Paper:</b> {html.escape(paper)}<br><b>Measured:</b> "
                             f"{html.escape(measured)} &mdash; {mark}</div>")
        parts.append("</body></html>")
        write_file(os.path.join(self.out, "index.html"), "\n".join(parts))


def scenario(ramp, case, keep=False, crane=CRANE, mode=MODE):
    accel, decel = cases(mode)[case]
    return inshape.run_scenario(crane, ramp, accel, decel, keep_trajectory=keep)


def cases(mode):
    zv = inshape.family("zv", mode)
    ei = inshape.family("ei", mode)
    zo = inshape.design_zv_zo(mode).shaper
    return {"unshaped": (None, None), "estop": (zv, None), "zv": (zv, zv), "ei": (ei, ei), "zv-zo": (zv, zo)}


def fig1(rep):
    m = inshape.Mode(1.0)
    zv = inshape.family("zv", m)
    pulse = inshape.VelocityProfile([0, 0, 2.25, 2.25], [0, 1, 1, 0])
    shaped = inshape.shape(pulse, zv)
    t = np.linspace(0, 5, 2001)
    osc = inshape.CraneParameters(cable_length=9.80665 / (2 * np.pi) ** 2, max_velocity=1.0)  # a 1 Hz oscillator
    un = inshape.simulate(osc, pulse, end_time=5, output_period=0.0025)
    sh = inshape.simulate(osc, shaped, end_time=5, output_period=0.0025)
    late = un.t > 3
    res_un = np.abs(un.payload_x[late] - un.trolley_x[late]).max()
    res_sh = np.abs(sh.payload_x[late] - sh.trolley_x[late]).max()
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.2))
    plots.velocity(ax[0], pulse, t, label="pulse")
    plots.impulses(ax[1], zv, 1.0)
    ax[1].set_title("ZV shaper")
    plots.velocity(ax[0], shaped, t, label="ZV-shaped")
    ax[0].legend()
    ax[0].set_title("velocity command")
    ax[2].plot(un.t, un.payload_x, label="unshaped")
    ax[2].plot(sh.t, sh.payload_x, label="ZV-shaped")
    ax[2].set_xlabel("time [s]"), ax[2].set_ylabel("oscillator position"), ax[2].legend()
    ax[2].set_title("oscillator response")
    rep.figure("fig01_shaping_process", fig, "Fig. 1 - The input shaping process",
               [("When the pulse is properly shaped, the oscillator moves without residual vibration.",
                 f"residual swing after the move: unshaped {res_un:.3f}, ZV-shaped {res_sh:.1e} (same units)",
                 res_sh < 1e-9 < res_un)])


def fig2(rep):
    zv = inshape.family("zv", MODE)
    ramp = 1.0
    cmd = inshape.VelocityProfile.trapezoid(0, V, ramp, 30)
    shaped = inshape.shape(cmd, zv)
    t = np.linspace(28, 36, 3001)
    u, s = cmd.velocity(t), shaped.velocity(t)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, u, label="unshaped")
    ax.plot(t, s, label="ZV-shaped")
    after = t >= 30
    ax.fill_between(t[after], 0, u[after], hatch="//", facecolor="none", edgecolor="C0", label="unshaped overtravel")
    ax.fill_between(t[after], u[after], np.maximum(s[after], u[after]), color="C1", alpha=0.35,
                    label="shaper-induced overtravel")
    ax.axvline(30, color="k", ls=":")
    ax.text(30.05, 0.02, '"Stop Now"')
    ax.set_xlabel("time [s]"), ax.set_ylabel("velocity [m/s]"), ax.legend(fontsize=8)
    area_u = cmd.position(np.array([100.0]))[0] - cmd.position(np.array([30.0]))[0]
    area_s = shaped.position(np.array([100.0]))[0] - shaped.position(np.array([30.0]))[0]
    eq1 = zv.overtravel(V)
    rep.figure("fig02_05_overtravel", fig, "Figs. 2 and 5 - Overtravel during deceleration",
               [("The shaper-induced overtravel (shaded) is V_stop * sum A_i t_i (eq 1), independent of the command.",
                 f"shaded area {area_s - area_u:.6f} m; eq 1 gives {eq1:.6f} m (hatched, unshaped: {area_u:.4f} m = V*Tr/2)",
                 abs(area_s - area_u - eq1) < 1e-9)])


def fig6(rep):
    m = inshape.Mode(1.0)
    positive = [("ZV", "zv"), ("MZV", "mzv"), ("ZVD", "zvd"), ("EI", "ei"), ("ZVDD", "zvdd"), ("2-hump EI", "ei2"),
                ("3-hump EI", "ei3")]
    unity = [("UM-ZV", "um-zv"), ("UM-ZVD", "um-zvd"), ("UM-EI", "um-ei")]
    values = [(n, inshape.family(k, m).normalized_overtravel(1.0), inshape.insensitivity(inshape.family(k, m), m).width)
              for n, k in positive + unity]
    zo = [("ZV-ZO", inshape.design_zv_zo(m).shaper), ("SI-ZO 0.06", inshape.design_si_zo(m, 0.06).shaper),
          ("SI-ZO 0.40", inshape.design_si_zo(m, 0.40).shaper)]
    values += [(n, s.normalized_overtravel(1.0), inshape.insensitivity(s, m).width) for n, s in zo]
    fig, ax = plt.subplots(figsize=(10, 3.8))
    colors = ["C0"] * len(positive) + ["C1"] * len(unity) + ["C2"] * len(zo)
    ax.bar([v[0] for v in values], [v[1] for v in values], color=colors)
    ax.axvline(len(positive) - 0.5, color="k")
    ax.axvline(len(positive) + len(unity) - 0.5, color="k", ls=":")
    ax.set_ylabel("normalized overtravel $\\bar{x}^+$")
    ax.tick_params(axis="x", rotation=30)
    for i, v in enumerate(values):
        ax.text(i, v[1] + 0.01, f"{v[1]:.3f}", ha="center", fontsize=7)
    d = {v[0]: v[1] for v in values}
    ordered = [d[n] for n, _ in positive]
    rep.figure("fig06_normalized_overtravel", fig, "Fig. 6 - Normalized overtravel of common shapers",
               [("Positive shapers: the more robust, longer ones produce more overtravel.",
                 "xbar+ " + ", ".join(f"{n} {d[n]:.3f}" for n, _ in positive),
                 all(np.diff([d[n] for n in ("ZV", "ZVD", "ZVDD")]) > 0) and d["3-hump EI"] > d["2-hump EI"] > d["EI"]),
                ("Shorter unity-magnitude shapers overtravel less than their positive counterparts.",
                 f"UM-ZV {d['UM-ZV']:.3f} < ZV {d['ZV']:.3f}; UM-ZVD {d['UM-ZVD']:.3f} < ZVD {d['ZVD']:.3f}; "
                 f"UM-EI {d['UM-EI']:.3f} < EI {d['EI']:.3f}",
                 d["UM-ZV"] < d["ZV"] and d["UM-ZVD"] < d["ZVD"] and d["UM-EI"] < d["EI"]),
                ("ZO shapers add no overtravel.", f"ZV-ZO {d['ZV-ZO']:.1e}, SI-ZO {d['SI-ZO 0.06']:.1e} / {d['SI-ZO 0.40']:.1e}",
                 max(abs(d["ZV-ZO"]), abs(d["SI-ZO 0.06"]), abs(d["SI-ZO 0.40"])) < 1e-8)],
               "Blue: positive shapers; orange: unity magnitude; green: zero overtravel (ours).")


def sweep_table(names):
    rows = inshape.sweep(CRANE, list(RAMPS), names)
    fields = ("trolley_overtravel_final", "trolley_overtravel_max", "payload_overshoot_max", "payload_offset_final",
              "residual_amplitude", "max_swing_angle", "command_end_time", "ramp_time")
    out = {n: {k: np.array([getattr(r, k) for r in rows if r.shaper == n]) for k in fields} for n in names}
    return out


def fig7(rep):
    names = ["unshaped", "estop", "zv", "ei"]
    s = sweep_table(names)
    labels = {"unshaped": "Unshaped", "estop": "Unshaped (E-stop)", "zv": "ZV", "ei": "EI"}
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.8))
    for n in names:
        ax[0].plot(RAMPS, s[n]["trolley_overtravel_final"], label=labels[n])
        ax[1].plot(RAMPS, s[n]["payload_overshoot_max"], label=labels[n])
    ax[0].set_title("(a) trolley overtravel"), ax[1].set_title("(b) maximum payload overshoot")
    for a in ax:
        a.set_xlabel("ramp time [s]"), a.set_ylabel("[m]"), a.legend(), a.grid(alpha=0.3)
    extra_zv = s["zv"]["trolley_overtravel_final"] - s["unshaped"]["trolley_overtravel_final"]
    extra_ei = s["ei"]["trolley_overtravel_final"] - s["unshaped"]["trolley_overtravel_final"]
    def crossing(stop):
        rows = inshape.sweep(CRANE, list(RAMPS), ["unshaped", "zv"], stop_time=stop)
        un = np.array([r.payload_overshoot_max for r in rows if r.shaper == "unshaped"])
        zv = np.array([r.payload_overshoot_max for r in rows if r.shaper == "zv"])
        below = RAMPS[zv < un]
        return below.max() if below.size else 0.0
    cross = crossing(30.0)
    # The unshaped overshoot includes the swing left by the unshaped acceleration, whose phase at the
    # stop-now instant depends on the stop time: scan one swing period of stop times.
    crossings = [crossing(30.0 + k * TAU / 8) for k in range(8)]
    rep.figure("fig07_sweep", fig, "Fig. 7 - Overtravel and overshoot against ramp time (unshaped, E-stop, ZV, EI)",
               [("The overtravel caused by shaping stays constant over ramp time (same slopes), as eq 2 predicts.",
                 f"ZV adds {extra_zv.min():.6f}..{extra_zv.max():.6f} m (0.25 V tau = {0.25 * V * TAU:.6f}); EI adds "
                 f"{extra_ei.min():.6f}..{extra_ei.max():.6f} m (0.5 V tau = {0.5 * V * TAU:.6f})",
                 np.ptp(extra_zv) < 1e-8 and np.ptp(extra_ei) < 1e-8),
                ("Shaped commands overtravel more than unshaped at all ramp times.",
                 f"min ZV - unshaped {extra_zv.min():.4f} m", extra_zv.min() > 0),
                ("For ramp times below 1.5 s the ZV payload overshoot is below the unshaped one.",
                 f"ZV payload overshoot is below unshaped for ramp times up to {cross:.1f} s with stop-now at 30 s; "
                 f"over stop times spanning one swing period the crossing moves between {min(crossings):.1f} and "
                 f"{max(crossings):.1f} s (the unshaped acceleration's swing adds with a phase set by the stop time, "
                 f"which the paper does not give)",
                 abs(cross - 1.5) < 0.25)])


def fig8_9(rep):
    ramp = 1.0
    un = scenario(ramp, "unshaped", keep=True)
    zo = scenario(ramp, "zv-zo", keep=True)
    fig, ax = plt.subplots(figsize=(8, 3.8))
    for label, r in (("unshaped", un), ("ZV-ZO", zo)):
        tr = r.trajectory
        x0 = np.interp(30.0, tr.t, tr.trolley_x)
        w = (tr.t > 25) & (tr.t < 45)
        ax.plot(tr.t[w], tr.trolley_x[w] - x0, label=f"{label} trolley")
        ax.plot(tr.t[w], tr.payload_x[w] - x0, ls="--", label=f"{label} payload")
    ax.axvline(30, color="k", ls=":")
    ax.set_xlabel("time [s]"), ax.set_ylabel("position beyond stop-now [m]"), ax.legend(fontsize=8), ax.grid(alpha=0.3)
    rep.figure("fig08_zv_zo_response", fig, f"Fig. 8 - Responses to unshaped and ZV-ZO velocity profiles (ramp {ramp} s)",
               [("ZV-ZO trolley and payload briefly travel beyond the final position, then return to the unshaped final position.",
                 f"ZV-ZO trolley max {zo.trolley_overtravel_max:.4f} m, final {zo.trolley_overtravel_final:.4f} m; "
                 f"unshaped final {un.trolley_overtravel_final:.4f} m",
                 zo.trolley_overtravel_max > zo.trolley_overtravel_final and
                 abs(zo.trolley_overtravel_final - un.trolley_overtravel_final) < 1e-9)])

    s = sweep_table(["unshaped", "zv-zo"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.8))
    ax[0].plot(RAMPS, s["unshaped"]["trolley_overtravel_final"], label="Unshaped")
    ax[0].plot(RAMPS, s["zv-zo"]["trolley_overtravel_final"], "--", label="ZV-ZO final")
    ax[0].plot(RAMPS, s["zv-zo"]["trolley_overtravel_max"], label="ZV-ZO max")
    ax[1].plot(RAMPS, s["unshaped"]["payload_overshoot_max"], label="Unshaped max")
    ax[1].plot(RAMPS, s["zv-zo"]["payload_offset_final"], "--", label="ZV-ZO final")
    ax[1].plot(RAMPS, s["zv-zo"]["payload_overshoot_max"], label="ZV-ZO max")
    ax[0].set_title("(a) trolley overtravel"), ax[1].set_title("(b) payload overshoot")
    for a in ax:
        a.set_xlabel("ramp time [s]"), a.set_ylabel("[m]"), a.legend(), a.grid(alpha=0.3)
    d_final = np.abs(s["zv-zo"]["trolley_overtravel_final"] - s["unshaped"]["trolley_overtravel_final"]).max()
    margin = (s["unshaped"]["payload_overshoot_max"] - s["zv-zo"]["payload_overshoot_max"]).min()
    rep.figure("fig09_zv_zo_sweep", fig, "Fig. 9 - ZV-ZO overtravel and overshoot against ramp time",
               [("The final trolley overtravel with ZV-ZO is identical to the unshaped one at all ramp times.",
                 f"largest difference over 0-3 s: {d_final:.1e} m", d_final < 1e-8),
                ("The maximum ZV-ZO payload overshoot stays below the unshaped one at all ramp times.",
                 f"smallest margin (unshaped - ZV-ZO): {margin:.4f} m", margin > 0)])


def fig10_12(rep):
    m = inshape.Mode(1.0)
    zv, zo = inshape.family("zv", m), inshape.design_zv_zo(m).shaper
    fig, ax = plt.subplots(figsize=(7, 3.8))
    plots.sensitivity(ax, {"ZV": zv, "ZV-ZO": zo}, m, 0.8, 1.2)
    i_zv, i_zo = inshape.insensitivity(zv, m).width, inshape.insensitivity(zo, m).width
    rep.figure("fig10_zv_zo_sensitivity", fig, "Fig. 10 - Sensitivity of ZV-ZO against ZV",
               [("I(5%) of ZV-ZO is 0.03, half the 0.06 of ZV.", f"ZV-ZO {i_zo:.4f}, ZV {i_zv:.4f}",
                 abs(i_zo - 0.03) < 0.003 and abs(i_zv - 0.06) < 0.005)])

    si6, si40 = inshape.design_si_zo(m, 0.06), inshape.design_si_zo(m, 0.40)
    fig, ax = plt.subplots(figsize=(7, 3.8))
    plots.sensitivity(ax, {f"SI-ZO I(5%)=0.06 ({si6.impulses} impulses)": si6.shaper,
                           f"SI-ZO I(5%)=0.40 ({si40.impulses} impulses)": si40.shaper}, m, 0.5, 1.5)
    w6, w40 = si6.insensitivity.width, si40.insensitivity.width
    rep.figure("fig11_si_zo_sensitivity", fig, "Fig. 11 - Sensitivity curves of two SI-ZO shapers",
               [("SI-ZO shapers can be designed for the insensitivity of ZV (0.06) and EI (0.40), with zero overtravel.",
                 f"certified: I(5%) = {w6:.4f} and {w40:.4f}; xbar+ = {si6.normalized_overtravel:.1e} and "
                 f"{si40.normalized_overtravel:.1e}", w6 >= 0.06 - 1e-6 and w40 >= 0.40 - 1e-6),
                ("Robust ZO costs more impulses and a longer shaper than ZV-ZO.",
                 f"ZV-ZO 3 impulses {zo.duration:.3f} tau; SI-ZO 0.06: {si6.impulses} impulses {si6.duration_s:.3f} tau; "
                 f"SI-ZO 0.40: {si40.impulses} impulses {si40.duration_s:.3f} tau",
                 si6.duration_s > zo.duration and si40.impulses > 3)])

    fig, ax = plt.subplots(figsize=(8, 3.8))
    over = {}
    for label, r in (("SI-ZO I=0.06", si6), ("SI-ZO I=0.40", si40)):
        res = inshape.run_scenario(CRANE, 0.5, inshape.family("zv", MODE), r.shaper.retuned(1.0, MODE.frequency_hz),
                                   keep_trajectory=True)
        tr = res.trajectory
        x0 = np.interp(30.0, tr.t, tr.trolley_x)
        w = (tr.t > 28) & (tr.t < 50)
        ax.plot(tr.t[w], tr.payload_x[w] - x0, label=label)
        over[label] = res.payload_overshoot_max
    ax.axvline(30, color="k", ls=":")
    ax.set_xlabel("time [s]"), ax.set_ylabel("payload beyond stop-now [m]"), ax.legend(), ax.grid(alpha=0.3)
    rep.figure("fig12_si_zo_payload", fig, "Fig. 12 - Payload responses to SI-ZO commands (5 m crane, ramp 0.5 s)",
               [("The maximum payload overshoot of SI-ZO I(5%)=0.40 is larger than that of SI-ZO I(5%)=0.06.",
                 f"{over['SI-ZO I=0.40']:.4f} m against {over['SI-ZO I=0.06']:.4f} m",
                 over["SI-ZO I=0.40"] > over["SI-ZO I=0.06"])])


def table1(rep):
    rows, worst = [], 0.0
    for z in np.linspace(0, 0.3, 7):
        m = inshape.Mode(1.0, float(z))
        solved, fit = inshape.design_zv_zo(m).shaper, inshape.zv_zo_fit(m)
        err = max(np.abs(solved.times - fit.times).max(), np.abs(solved.amplitudes - fit.amplitudes).max())
        worst = max(worst, err)
        v = inshape.residual_vibration(fit, np.array([1.0]), float(z))[0]
        rows.append(f"<tr><td>{z:.2f}</td><td>{solved.amplitudes[0]:.4f}</td><td>1.0000</td><td>{solved.amplitudes[2]:.4f}</td>"
                    f"<td>{solved.times[1]:.4f}</td><td>{solved.times[2]:.4f}</td><td>{err:.1e}</td><td>{v:.1e}</td></tr>")
    table = ("<table><tr><th>zeta</th><th>A1</th><th>A2</th><th>A3</th><th>t2/tau</th><th>t3/tau</th>"
             "<th>fit error</th><th>V of fit</th></tr>" + "".join(rows) + "</table>")
    rep.table("Table I - ZV-ZO shapers for damped systems (ours)", table,
              [("Curve fits over 0 <= zeta <= 0.3 with a maximum error below 0.05 %.",
                f"our degree-8 fits (docs/table1.md): largest error against the solver {worst:.1e} (absolute, in tau)",
                worst < 5e-4)],
              "The paper's coefficients are not available; these come from our certified solver, fitted by "
              "<code>scripts/fit_zv_zo.cpp</code>. At zeta = 0 the solver gives seed eq 6.<br>")


def portable_crane(rep):
    # Section V: ~0.38 m move, accel ramp 0.2 s (ZV-shaped except unshaped), decel ramps 0.2-1.2 s.
    length, vmax = 0.75, 0.2  # assumed: the paper gives neither the cable length nor the speed
    crane = inshape.CraneParameters(cable_length=length, max_velocity=vmax)
    mode = inshape.pendulum_mode(crane)
    zv = inshape.family("zv", mode)
    sizo = inshape.design_si_zo(mode, 0.06).shaper
    identity = inshape.Shaper([1.0], [0.0])
    stop = 0.38 / vmax + 0.1  # trolley at 0.38 m at stop-now (unshaped)
    ramps = np.round(np.arange(0.2, 1.21, 0.2), 3)
    res = {k: [] for k in ("unshaped", "estop", "si-zo")}
    for tr in ramps:
        cmd = inshape.VelocityProfile([0, 0.2, stop, stop + tr], [0, vmax, vmax, 0])
        for key, (a, d) in {"unshaped": (identity, identity), "estop": (zv, identity), "si-zo": (zv, sizo)}.items():
            shaped = inshape.shape_dual(cmd, a, d)
            sim = inshape.simulate(crane, shaped, end_time=stop + 20, output_period=0.001)
            x0 = shaped.position(np.array([stop]))[0]
            after = sim.t >= stop
            res[key].append({"payload_max": (sim.payload_x[after] - x0).max(),
                             "payload_final": sim.payload_x[-1] - x0,
                             "trolley_max": (sim.trolley_x[after] - x0).max(),
                             "trolley_final": sim.trolley_x[-1] - x0})
    get = lambda k, f: np.array([r[f] for r in res[k]])
    theory = vmax * ramps / 2
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
    ax[0].plot(ramps, get("unshaped", "payload_max"), "o-", label="unshaped payload max")
    ax[0].plot(ramps, get("estop", "payload_max"), "s-", label="E-stop payload max")
    ax[0].plot(ramps, theory, "k--", label="unshaped trolley overtravel (theory)")
    ax[0].set_title("Fig. 14 - unshaped commands")
    ax[1].plot(ramps, get("si-zo", "trolley_max"), "o-", label="SI-ZO trolley max")
    ax[1].plot(ramps, get("si-zo", "trolley_final"), "s-", label="SI-ZO trolley final")
    ax[1].plot(ramps, theory, "k--", label="unshaped final (theory)")
    ax[1].set_title("Fig. 15(a) - SI-ZO trolley overtravel")
    ax[2].plot(ramps, get("si-zo", "payload_max"), "o-", label="SI-ZO payload max")
    ax[2].plot(ramps, get("si-zo", "payload_final"), "s-", label="SI-ZO payload final")
    ax[2].plot(ramps, get("unshaped", "payload_max"), "k:", label="unshaped payload max")
    ax[2].set_title("Fig. 15(b) - SI-ZO payload overshoot")
    for a in ax:
        a.set_xlabel("deceleration ramp time [s]"), a.set_ylabel("[m]"), a.legend(fontsize=7), a.grid(alpha=0.3)
    final_err = np.abs(get("si-zo", "trolley_final") - theory).max()
    margin = (get("unshaped", "payload_max") - get("si-zo", "payload_final")).min()
    rep.figure("fig14_15_portable_crane", fig, "Figs. 14-15 - The portable-crane experiment, re-run in simulation",
               [("The maximum payload overshoot of unshaped commands exceeds the trolley overtravel.",
                 f"smallest excess (unshaped payload max - theory): {(get('unshaped', 'payload_max') - theory).min():.4f} m",
                 (get("unshaped", "payload_max") > theory).all()),
                ("With SI-ZO [I(5%)=0.06] the final trolley overtravel equals the unshaped one.",
                 f"largest difference from V*Tr/2: {final_err:.1e} m", final_err < 1e-6),
                ("SI-ZO gives less final payload overshoot than the unshaped cases at all ramp times.",
                 f"smallest margin: {margin:.4f} m", margin > 0)],
               f"Assumed (not given in the paper): cable length {length} m (f = {mode.frequency_hz:.3f} Hz) and "
               f"trolley speed {vmax} m/s; stop-now at {stop:.2f} s so that the unshaped trolley is at 0.38 m. "
               "Acceleration ramp 0.2 s, ZV-shaped except in the unshaped case.")


def placement_study(rep):
    # Issue 23: virtual operators place a load with each shaper case on the nonlinear crane, through
    # the library's real-time filter (inshape study; docs/study.md has the models and the metrics).
    import json
    study = json.loads(inshape._inshape.study_json(operators=25, seed=1))  # 100 operators per case: seconds
    shapers = [s["label"] for s in study["config"]["shapers"]]
    models = study["config"]["models"]
    summ = {(s["model"], s["shaper"]): s for s in study["summaries"]}
    cmp = {(c["model"], c["a"], c["b"], c["metric"]): c for c in study["comparisons"]}
    fig, axes = plt.subplots(3, len(models), figsize=(4 * len(models), 9.5), sharex=True)
    rows = [("overshoot_payload_m", "payload overshoot [m]"), ("placed", "placed and settled [%]"),
            ("corrections", "corrective moves")]
    x = np.arange(len(shapers))
    for j, model in enumerate(models):
        for i, (metric, label) in enumerate(rows):
            ax = axes[i][j]
            if metric == "placed":  # a fraction: "never placed" has no time to draw
                ax.bar(x, [100 * summ[(model, s)]["placed_fraction"] for s in shapers], color="#1a7f37", alpha=0.8)
                ax.set_ylim(0, 105)
            else:
                m = [summ[(model, s)]["metrics"][metric] for s in shapers]
                med = np.array([v["median"] for v in m], dtype=float)
                lo = np.array([v["median"] if v["lo"] is None else v["lo"] for v in m], dtype=float)
                hi = np.array([v["median"] if v["hi"] is None else v["hi"] for v in m], dtype=float)
                ax.bar(x, med, color="#4a78b5", alpha=0.8)
                ax.errorbar(x, med, yerr=[med - lo, hi - med], fmt="none", ecolor="k", capsize=3)
                ax.set_ylim(0, max(1.15 * hi.max(), 1.0 if metric == "corrections" else 0.05))
            ax.set_title(f"{model}: {label}", fontsize=9)
            ax.grid(alpha=0.3, axis="y")
            if i == len(rows) - 1:
                ax.set_xticks(x, shapers, rotation=60, ha="right", fontsize=7)
    fig.suptitle("Virtual operators: median and 95 % interval per shaper case "
                 f"({study['config']['operators']} operators per model, 5 m cable, Vmax 0.35 m/s)", fontsize=10)

    def c(model, a, b, metric="overshoot_payload_m"):
        return cmp[(model, a, b, metric)]

    def d(x):  # a median difference is null when it is infinite (never placed on one side)
        return float("inf") if x is None else x

    def med(model, s, metric="overshoot_payload_m"):
        return summ[(model, s)]["metrics"][metric]["median"]

    rel = c("release", "ZV/ZV-ZO", "ZV")
    rel_t = c("release", "ZV/ZV-ZO", "ZV", "overshoot_trolley_m")
    creep = c("creep", "ZV/ZV-ZO", "ZV")
    corr = c("corrector", "ZV/ZV-ZO", "ZV", "corrections")
    corr_t = c("corrector", "ZV/ZV-ZO", "ZV", "time_to_place_s")
    xo_t = c("crossover", "ZV/ZV-ZO", "ZV", "time_to_place_s")
    holds = rel["median_difference"] < 0 and rel["p_value"] < 0.05
    claims = [
        ("ZO shapers reduce the overshoot of a human-operated crane: an operator who releases when the load "
         "reaches the target overshoots less with ZV/ZV-ZO than with ZV.",
         f"release model, payload overshoot: ZV/ZV-ZO median {med('release', 'ZV/ZV-ZO'):.3f} m vs ZV "
         f"{med('release', 'ZV'):.3f} m (unshaped {med('release', 'unshaped'):.3f} m); paired median difference "
         f"{rel['median_difference']:.3f} m, Wilcoxon p = {rel['p_value']:.2g}, rank-biserial r = "
         f"{rel['rank_biserial']:.2f}; trolley overshoot difference {rel_t['median_difference']:.3f} m", holds),
        ("(extension) The same holds for an operator who creeps up to the target.",
         f"creep model, payload overshoot: ZV/ZV-ZO {med('creep', 'ZV/ZV-ZO'):.3f} m vs ZV {med('creep', 'ZV'):.3f} m; "
         f"median difference {creep['median_difference']:.3f} m, p = {creep['p_value']:.2g}, r = "
         f"{creep['rank_biserial']:.2f}", creep["median_difference"] < 0 and creep["p_value"] < 0.05),
        ("(extension) ... and for an operator who corrects with taps (fewer corrective moves, placed sooner).",
         f"corrector model: corrections ZV/ZV-ZO {med('corrector', 'ZV/ZV-ZO', 'corrections'):.1f} vs ZV "
         f"{med('corrector', 'ZV', 'corrections'):.1f} (median difference {corr['median_difference']:.2f}, p = "
         f"{corr['p_value']:.2g}); time to place difference {d(corr_t['median_difference']):.2f} s (p = "
         f"{corr_t['p_value']:.2g}); EI/SI-ZO vs EI taps: "
         f"{c('corrector', 'EI/SI-ZO', 'EI', 'corrections')['median_difference']:+.1f} (p = "
         f"{c('corrector', 'EI/SI-ZO', 'EI', 'corrections')['p_value']:.2g})",
         corr["median_difference"] <= 0 and d(corr_t["median_difference"]) <= 0),
        ("(extension) ... and for an operator who tracks the load continuously (McRuer's crossover model).",
         f"crossover model, time to place ZV/ZV-ZO vs ZV: median difference {d(xo_t['median_difference']):+.1f} s "
         f"(p = {xo_t['p_value']:.2g}, r = {xo_t['rank_biserial']:.2f}); placed "
         f"{100 * summ[('crossover', 'ZV/ZV-ZO')]['placed_fraction']:.0f} % vs "
         f"{100 * summ[('crossover', 'ZV')]['placed_fraction']:.0f} %",
         d(xo_t["median_difference"]) <= 0),
        ("(the seed's policy) Every decreasing change through the ZO shaper (Section IV-A) serves people's input.",
         "placed with the seed's policy vs the balanced default, ZV/ZV-ZO: corrector "
         f"{100 * summ[('corrector', 'ZV/ZV-ZO paper')]['placed_fraction']:.0f} % vs "
         f"{100 * summ[('corrector', 'ZV/ZV-ZO')]['placed_fraction']:.0f} %, crossover "
         f"{100 * summ[('crossover', 'ZV/ZV-ZO paper')]['placed_fraction']:.0f} % vs "
         f"{100 * summ[('crossover', 'ZV/ZV-ZO')]['placed_fraction']:.0f} % (short taps and jittery input "
         "leave the acceleration's lag behind: the trolley stops short)",
         summ[('corrector', 'ZV/ZV-ZO paper')]['placed_fraction'] >= summ[('corrector', 'ZV/ZV-ZO')]['placed_fraction']),
    ]
    rep.figure("study_virtual_operators", fig, "Issue 23 - Virtual operators placing a load (inshape study)", claims,
               "Four operator models (docs/study.md) with reaction time 0.15-0.4 s, perception noise, speed and "
               "target distance drawn per operator, each driving every shaper case on the same target through the "
               "library's real-time filter and nonlinear crane; paired Wilcoxon signed-rank tests. "
               f"Computed in {study['elapsed_s']:.1f} s by <code>inshape._inshape.study_json</code> "
               "(<code>inshape study --operators 25 --json</code>; the README and docs/study.md quote the 50-operator "
               "default).")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default="report")
    args = p.parse_args(argv)
    start = time.perf_counter()
    rep = Report(args.out)
    from .identify_report import crane_identification  # issue 13
    for step in (fig1, fig2, fig6, fig7, fig8_9, fig10_12, table1, portable_crane, crane_identification,
                 placement_study):
        step(rep)
    rep.write(time.perf_counter() - start)
    print(os.path.abspath(os.path.join(args.out, "index.html")))


if __name__ == "__main__":
    main()
