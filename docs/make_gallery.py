"""Build docs/gallery.png from the golden images (one tile per effect's default preset).

    python docs/make_gallery.py
"""

from pathlib import Path

from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parents[1]
TILE, COLS, LABEL = 256, 5, 22


def main() -> None:
    tiles = sorted((ROOT / "screenshots").glob("*/default.png"))
    rows = (len(tiles) + COLS - 1) // COLS
    sheet = Image.new("RGB", (COLS * TILE, rows * (TILE + LABEL)), (20, 20, 24))
    draw = ImageDraw.Draw(sheet)
    for i, path in enumerate(tiles):
        x, y = (i % COLS) * TILE, (i // COLS) * (TILE + LABEL)
        sheet.paste(Image.open(path).convert("RGB").resize((TILE, TILE)), (x, y))
        draw.text((x + 8, y + TILE + 4), path.parent.name, fill=(220, 220, 220))
    out = ROOT / "docs" / "gallery.png"
    sheet.save(out, optimize=True)
    print(f"wrote {out} ({len(tiles)} effects)")


if __name__ == "__main__":
    main()
