#!/usr/bin/python3
"""Frames of biped_sim --render (DIR/frame_NNNNN.ppm) to an animated GIF, and optionally a strip.

  /usr/bin/python3 scripts/frames_to_gif.py DIR out.gif [--fps F] [--from T --to T] [--scale S]
                                                         [--strip out.png --strip-frames N]

--fps is the rate the frames were rendered at (biped_sim --render-fps, default 25); --from/--to
pick a window in simulated seconds; --scale shrinks each frame; --strip writes N frames evenly
spaced over the window side by side. Needs Pillow (Debian's python3-pil, a dependency of
python3-matplotlib).
"""
import glob
import sys

from PIL import Image


def arg(name, default, cast=float):
    return cast(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    d, out = sys.argv[1], sys.argv[2]
    fps, scale = arg("--fps", 25.0), arg("--scale", 1.0)
    files = sorted(glob.glob(d + "/frame_*.ppm"))
    t0, t1 = arg("--from", 0.0), arg("--to", len(files) / fps)
    files = [f for i, f in enumerate(files) if t0 <= i / fps < t1]
    if not files:
        print("no frames in the window")
        return 1
    frames = []
    for f in files:
        im = Image.open(f).convert("RGB")
        if scale != 1.0:
            im = im.resize((int(im.width * scale), int(im.height * scale)), Image.LANCZOS)
        frames.append(im)
    palette = frames[len(frames) // 2].quantize(colors=64)
    gif = [im.quantize(palette=palette, dither=Image.NONE) for im in frames]
    gif[0].save(out, save_all=True, append_images=gif[1:], duration=int(round(1000 / fps)), loop=0, optimize=True)
    print(f"{out}: {len(gif)} frames, {frames[0].width}x{frames[0].height}, {t0:g}-{t0 + len(gif) / fps:g} s")
    if "--strip" in sys.argv:
        n = arg("--strip-frames", 6, int)
        pick = [frames[round(i * (len(frames) - 1) / max(n - 1, 1))] for i in range(n)]
        strip = Image.new("RGB", (sum(p.width for p in pick), pick[0].height))
        x = 0
        for p in pick:
            strip.paste(p, (x, 0))
            x += p.width
        strip.save(sys.argv[sys.argv.index("--strip") + 1])
        print(f"{sys.argv[sys.argv.index('--strip') + 1]}: {n} frames side by side")
    return 0


if __name__ == "__main__":
    sys.exit(main())
