"""PNG renders of a block specimen: the bond network (paper Fig. 3) and a mid-plane cut
through the punctured block with broken bonds marked (Fig. 5).

They live with the specimen, not in :mod:`plugcal.report`, because a puncture run writes
them into its own directory (:mod:`plugcal.specimen.run`); the report only embeds them."""

from __future__ import annotations

import io

import numpy as np


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return buf.getvalue()


def render_block(x, r, bond_i, bond_j, max_lines=4000) -> bytes:
    """Perspective view of the particles and (a sample of) their bonds, mm axes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    fig = plt.figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    xm = x * 1e3
    ax.scatter(xm[:, 0], xm[:, 1], xm[:, 2], s=4, c=xm[:, 2], cmap="copper", depthshade=True)
    if len(bond_i):
        step = max(1, len(bond_i) // max_lines)
        seg = np.stack([xm[bond_i[::step]], xm[bond_j[::step]]], axis=1)
        ax.add_collection3d(Line3DCollection(seg, colors="tab:blue", linewidths=0.3, alpha=0.5))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_box_aspect(np.ptp(xm, axis=0) + 1e-9)
    ax.set_title(f"{len(x)} particles, {len(bond_i)} bonds")
    return _png(fig)


def render_cut(x0, x, r, bond_i, bond_j, intact, cone=None, apex_z=None, half_width=None) -> bytes:
    """Slab |y| < 2R through the axis: particles, intact bonds (grey), broken (red)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    hw = 2.0 * float(np.mean(r)) if half_width is None else half_width
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    sel = np.abs(x[:, 1]) < hw
    xm = x * 1e3
    ax.scatter(xm[sel, 0], xm[sel, 2], s=12, c="tan", edgecolors="k", linewidths=0.2)
    inb = sel[bond_i] & sel[bond_j]
    for mask, colour, width in ((inb & intact, "0.5", 0.5), (inb & ~intact, "red", 0.8)):
        # broken bonds are drawn between the particles' *initial* positions
        pts = x if colour == "0.5" else x0
        seg = np.stack([pts[bond_i[mask]][:, [0, 2]], pts[bond_j[mask]][:, [0, 2]]], axis=1) * 1e3
        ax.add_collection(LineCollection(seg, colors=colour, linewidths=width))
    if cone is not None and apex_z is not None:
        h = cone.height * 1e3
        rb = cone.base_diameter / 2 * 1e3
        az = apex_z * 1e3
        top = az + h + cone.shank_height * 1e3
        ax.plot([-rb, 0, rb], [az + h, az, az + h], "k-", lw=1.5)
        ax.plot([-rb, -rb], [az + h, top], "k-", lw=1.5)
        ax.plot([rb, rb], [az + h, top], "k-", lw=1.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"mid-plane cut: {int((~intact).sum())} of {len(intact)} bonds broken (red)")
    return _png(fig)


def render_stages(stages: dict, r, cone) -> bytes:
    """Mid-plane slabs at the puncture stages of the paper's Fig. 5 (a preparation,
    b half stroke, c lowest point, d return if run), with the cone outline."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [k for k in "abcd" if k in stages]
    titles = {"a": "(a) preparation", "b": "(b) puncture", "c": "(c) lowest point", "d": "(d) return"}
    fig, axes = plt.subplots(1, len(keys), figsize=(3.2 * len(keys), 3.6), squeeze=False)
    hw = 2.0 * float(np.mean(r))
    for ax, k in zip(axes[0], keys):
        x = stages[k]["x"] * 1e3
        sel = np.abs(x[:, 1]) < hw * 1e3
        ax.scatter(x[sel, 0], x[sel, 2], s=6, c="tan", edgecolors="k", linewidths=0.15)
        h = cone.height * 1e3
        rb = cone.base_diameter / 2 * 1e3
        az = stages[k]["cone_z"] * 1e3
        top = az + h + cone.shank_height * 1e3
        ax.plot([-rb, 0, rb], [az + h, az, az + h], "k-", lw=1.2)
        ax.plot([-rb, -rb], [az + h, top], "k-", lw=1.2)
        ax.plot([rb, rb], [az + h, top], "k-", lw=1.2)
        ax.set_aspect("equal")
        ax.set_title(titles[k], fontsize=9)
        ax.set_xlabel("x [mm]")
    axes[0][0].set_ylabel("z [mm]")
    return _png(fig)
