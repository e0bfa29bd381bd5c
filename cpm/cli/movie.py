"""``cpm movie RUN --out run.mp4|run.gif``: a movie of a run's frames, coloured as ``cpm view``
colours them (type, id, any cell column; optional chemical field heatmap; 3D: one slice).

Needs the ``viewer`` extra (``pip install -e ".[viewer]"``: imageio, and imageio-ffmpeg for
.mp4).  Each frame carries its MCS in a strip above the lattice.
"""
from __future__ import annotations

import os
import sys


def add_arguments(p):
    p.add_argument("run", help="run folder written by `cpm run ... --snapshot-every N`")
    p.add_argument("--out", required=True, help="movie file: .mp4 (H.264, imageio-ffmpeg) or .gif")
    p.add_argument("--color", help="colour cells by: type, id, volume, surface, xCOM, yCOM, zCOM or a cell "
                                   "column (default: the first categorical cell column, e.g. the protocell "
                                   "role, else type)")
    p.add_argument("--field", help="draw this chemical field as a heatmap")
    p.add_argument("--field-mode", choices=["under", "only"], default="under",
                   help="under: the field shows through Medium (default); only: the field alone, with borders")
    p.add_argument("--no-borders", action="store_true", help="no cell borders")
    p.add_argument("--axis", choices=["x", "y", "z"], default="z", help="3D runs: the slice axis (default z)")
    p.add_argument("--slice", type=int, help="3D runs: slice index (default: the middle)")
    p.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10)")
    p.add_argument("--scale", type=int, help="pixels per lattice site (default: fit ~800 pixels)")


def _label_strip(width: int, text: str):
    import numpy as np
    from PIL import Image, ImageDraw
    im = Image.new("RGB", (width, 18), (255, 255, 255))
    ImageDraw.Draw(im).text((4, 3), text, fill=(0, 0, 0))
    return np.asarray(im)


def main(args) -> int:
    import numpy as np
    from cpm.io.frames import FramesError, RunFrames
    from cpm.viewer.render import ColorError, Colorer, render
    ext = os.path.splitext(args.out)[1].lower()
    if ext not in (".mp4", ".gif"):
        print(f"error: --out {args.out}: the movie must end in .mp4 or .gif", file=sys.stderr)
        return 2
    if not args.fps > 0:
        print(f"error: --fps must be a positive number of frames per second, got {args.fps}", file=sys.stderr)
        return 2
    if args.scale is not None and args.scale < 1:
        print(f"error: --scale must be at least 1 pixel per site, got {args.scale}", file=sys.stderr)
        return 2
    try:
        import imageio.v2 as imageio
        if ext == ".mp4":
            import imageio_ffmpeg  # noqa: F401
    except ImportError as e:
        print(f"error: cpm movie needs the viewer extra ({e.name} is missing): pip install -e \".[viewer]\"",
              file=sys.stderr)
        return 1
    try:
        rf = RunFrames(args.run)
        frames = list(rf)
    except FramesError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if args.field and args.field not in rf.field_names:
        print(f"error: --field {args.field}: this run has " +
              (f"the fields {', '.join(rf.field_names)}" if rf.field_names else "no chemical fields"), file=sys.stderr)
        return 2
    color = args.color
    if color is None:
        from cpm.viewer.encode import default_color
        cols = [{"name": k, "kind": v[0]} for f in frames[:1] for k, v in f.columns.items()]
        color = default_color(cols).removeprefix("col:")
    try:
        colorer = Colorer(rf, color, frames)
    except ColorError as e:
        print(f"error: --color: {e}", file=sys.stderr)
        return 2
    frange = None
    if args.field:
        frange = (min(float(f.fields[args.field].min()) for f in frames),
                  max(float(f.fields[args.field].max()) for f in frames))
    n_axis = rf.dims["xyz".index(args.axis)]
    k = args.slice if args.slice is not None else (n_axis // 2 if rf.dims[2] > 1 else 0)
    if not 0 <= k < n_axis:
        print(f"error: --slice {k}: the {args.axis} axis has 0..{n_axis - 1}", file=sys.stderr)
        return 2
    images = []
    for f in frames:
        img = render(f, colorer, axis=args.axis, k=k, scale=args.scale, borders=not args.no_borders,
                     field=args.field, field_mode=args.field_mode, field_range=frange)
        label = f"MCS {f.mcs}   colour: {color}" + (f"   field {args.field}" if args.field else "") + \
            (f"   {args.axis} = {k}" if rf.dims[2] > 1 else "")
        img = np.concatenate([_label_strip(img.shape[1], label), img], axis=0)
        if ext == ".mp4":                 # H.264 wants even sizes: pad with white
            h, w = img.shape[:2]
            img = np.pad(img, ((0, (16 - h % 16) % 16), (0, (16 - w % 16) % 16), (0, 0)), constant_values=255)
        images.append(img)
    if ext == ".gif":
        imageio.mimsave(args.out, images, duration=1000.0 / args.fps, loop=0)
    else:
        with imageio.get_writer(args.out, fps=args.fps, codec="libx264", quality=8, macro_block_size=16) as w:
            for img in images:
                w.append_data(img)
    print(f"wrote {args.out} ({len(images)} frames, {os.path.getsize(args.out) / 1e6:.2f} MB)")
    return 0
