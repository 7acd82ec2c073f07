"""Draw the application icon: two garment outlines (a skirt and a top) sharing one panel.

Writes resources/icons/app/reconfig.svg and PNGs at the usual sizes, drawn from the same
geometry so the SVG and the PNGs agree.
    .venv/bin/python scripts/make_icons.py
"""

from pathlib import Path

from PIL import Image, ImageDraw

OUT = Path(__file__).resolve().parent.parent / "resources" / "icons" / "app"
SIZES = (16, 24, 32, 48, 64, 128, 256, 512)

# Geometry in a 64 x 64 box.
BACK = (4, 4, 60, 60)  # rounded square
TOP = [(14, 12), (26, 12), (32, 17), (38, 12), (50, 12), (54, 24), (46, 26), (46, 34), (18, 34), (18, 26), (10, 24)]
SKIRT = [(20, 36), (44, 36), (52, 56), (12, 56)]
PANEL = [(24, 26), (40, 26), (40, 44), (24, 44)]  # the shared panel, drawn across both
COLOURS = {"back": "#1f2a44", "top": "#f4a259", "skirt": "#5b8e7d", "panel": "#f4e285", "line": "#ffffff"}


def svg() -> str:
    def pts(p):
        return " ".join(f"{x},{y}" for x, y in p)

    return (
        '<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64" viewBox="0 0 64 64">\n'
        f'  <rect x="{BACK[0]}" y="{BACK[1]}" width="{BACK[2] - BACK[0]}" height="{BACK[3] - BACK[1]}" rx="12" '
        f'fill="{COLOURS["back"]}"/>\n'
        f'  <polygon points="{pts(TOP)}" fill="{COLOURS["top"]}"/>\n'
        f'  <polygon points="{pts(SKIRT)}" fill="{COLOURS["skirt"]}"/>\n'
        f'  <polygon points="{pts(PANEL)}" fill="{COLOURS["panel"]}" fill-opacity="0.85" stroke="{COLOURS["line"]}" '
        'stroke-width="1.5" stroke-dasharray="3 2"/>\n'
        '</svg>\n'
    )


def png(size: int) -> Image.Image:
    k = 4 * size / 64.0  # draw at 4x, then downsample for smooth edges
    im = Image.new("RGBA", (4 * size, 4 * size), (0, 0, 0, 0))
    d = ImageDraw.Draw(im)
    s = lambda p: [(x * k, y * k) for x, y in p]  # noqa: E731
    d.rounded_rectangle([BACK[0] * k, BACK[1] * k, BACK[2] * k, BACK[3] * k], radius=12 * k, fill=COLOURS["back"])
    d.polygon(s(TOP), fill=COLOURS["top"])
    d.polygon(s(SKIRT), fill=COLOURS["skirt"])
    d.polygon(s(PANEL), fill=COLOURS["panel"], outline=COLOURS["line"], width=max(1, int(1.5 * k)))
    return im.resize((size, size), Image.LANCZOS)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "reconfig.svg").write_text(svg(), encoding="utf-8")
    for size in SIZES:
        png(size).save(OUT / f"reconfig-{size}.png")


if __name__ == "__main__":
    main()
