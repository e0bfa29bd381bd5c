"""``cpm view RUN [--out FILE.html]``: one self-contained HTML player of a run's frames.

The page needs no server and no network (every script is inline; it opens from disk): play,
pause, step, time slider, speed; cells coloured by type, id or any cell column with a legend;
borders; a chemical field as a heatmap, alone or under the cells; hover shows the cell; 3D
runs as x/y/z slices; a plot of a summary column over time.  See docs/viewer.md.
"""
from __future__ import annotations

import os
import sys


def add_arguments(p):
    p.add_argument("run", help="run folder written by `cpm run ... --snapshot-every N`")
    p.add_argument("--out", help="HTML file to write (default: RUN/view.html)")
    p.add_argument("--every", type=int, default=1, metavar="K", help="keep every K-th frame (default 1: all)")
    p.add_argument("--max-frames", type=int, metavar="N", help="keep at most N frames (the first ones)")
    p.add_argument("--title", help="page title (default: the model's file name)")
    p.add_argument("--fields", metavar="NAMES", help="comma-separated chemical fields to include (default: all; "
                                                    "'none' for none: fields are stored exactly and dominate the size)")


def main(args) -> int:
    from cpm.io.frames import FramesError
    from cpm.viewer import write_html
    if args.every < 1:
        print(f"error: --every must be at least 1, got {args.every}", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.run, "view.html")
    try:
        fields = None if args.fields is None else [f for f in args.fields.split(",") if f and f != "none"]
        write_html(args.run, out, every=args.every, max_frames=args.max_frames, title=args.title, fields=fields)
    except FramesError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    size = os.path.getsize(out)
    print(f"wrote {out} ({size / 1e6:.2f} MB); open it in a browser (no server needed)")
    return 0
