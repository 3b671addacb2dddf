#!/usr/bin/env bash
# The images and numbers of docs/lesson.md: the lesson's own programs (run on Mesa under Xvfb,
# tests/lesson/capture.py) beside ex_lighting and ex_lighting_texture2 in both styles, and the
# view where ilumina's equation departs from the lesson's GLSL. Needs what the lesson parity
# test needs (bash scripts/setup.sh). Writes docs/images/lesson_styles.png and
# docs/images/lesson_specular.png and prints the comparison table.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
work=target/lesson-images
rm -rf "$work" && mkdir -p "$work"
cargo build -q --release -p examples --bin ex_lighting --bin ex_lighting_texture2
for style in lesson ilumina; do
    ./target/release/ex_lighting --style "$style" --out "$work/$style" >/dev/null
    ./target/release/ex_lighting_texture2 --style "$style" --out "$work/$style" >/dev/null
    ./target/release/ex_lighting --style "$style" --wireframe --out "$work/$style-wireframe" >/dev/null
done
cat >"$work/cubes.json" <<'EOF'
[["red_flat", ["1", "Q"]], ["rainbow_flat", ["5", "Q"]], ["rainbow_gouraud", ["W"]],
 ["red_gouraud_wireframe", ["1", "SPACE"]]]
EOF
cat >"$work/dice.json" <<'EOF'
[["dice_flat", ["Q"]], ["dice_phong", ["E"]]]
EOF
export PYTHONDONTWRITEBYTECODE=1
for program in ex_lighting ex_lighting_texture2; do
    plan=$work/cubes.json; [[ $program == ex_lighting_texture2 ]] && plan=$work/dice.json
    xvfb-run -a -s "-screen 0 1024x768x24" python3 tests/lesson/capture.py \
        "tests/lesson/grafica/examples/$program.py" "$work/program" "$plan" 2>/dev/null
done
python3 - "$work" <<'EOF'
import sys
import numpy as np
from PIL import Image, ImageDraw

work = sys.argv[1]
load = lambda path: np.asarray(Image.open(path).convert("RGB")).astype(int)
cells = ["red_flat", "rainbow_flat", "rainbow_gouraud", "dice_flat", "dice_phong"]
rows = [("the lesson's program", "program"), ("ilumina, default (--style lesson)", "lesson"),
        ("ilumina, --style ilumina", "ilumina")]
# The ilumina style writes sRGB: decoded back to linear 8-bit, what remains is the geometry,
# the flat source and the texture filter.
encoded = np.array([255 * (c / 255 / 12.92 if c / 255 <= 0.04045 else ((c / 255 + 0.055) / 1.055) ** 2.4)
                    for c in range(256)])
linear = lambda a: np.floor(encoded[a] + 0.5).astype(int)
print("| cell | default (`--style lesson`) | `--style ilumina` | `--style ilumina`, sRGB decoded |")
print("|---|---|---|---|")
for cell in cells:
    reference = load(f"{work}/program/{cell}.png")
    line = [cell]
    for image in [load(f"{work}/lesson/{cell}.png"), load(f"{work}/ilumina/{cell}.png"),
                  linear(load(f"{work}/ilumina/{cell}.png"))]:
        d = np.abs(image - reference).max(axis=2)
        line.append(f"{100 * (d <= 2).mean():.2f}% within 2/255, worst {d.max()}")
    print("| " + " | ".join(line) + " |")
size, label = 200, 18
sheet = Image.new("RGB", (size * len(cells), (size + label) * len(rows)), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for r, (title, folder) in enumerate(rows):
    draw.text((4, r * (size + label) + 3), title, fill=(0, 0, 0))
    for c, cell in enumerate(cells):
        image = Image.open(f"{work}/{folder}/{cell}.png").convert("RGB").resize((size, size), Image.LANCZOS)
        sheet.paste(image, (c * size, r * (size + label) + label))
sheet.save("docs/images/lesson_styles.png")
# Where the lesson's GLSL departs from SPEC §1: its specular term is not gated by n·l > 0, so
# the bottom face, turned away from the light, has a highlight that wireframe shows.
program = load(f"{work}/program/red_gouraud_wireframe.png")
ours = load(f"{work}/lesson-wireframe/red_gouraud.png")
d = np.abs(program - ours).max(axis=2)
print(f"\nred_gouraud_wireframe: {100 * (d <= 2).mean():.2f}% within 2/255, worst {d.max()}")
crop = lambda a: Image.fromarray(a.astype(np.uint8)).crop((100, 100, 500, 500)).resize((300, 300), Image.LANCZOS)
diff = np.zeros_like(program)
wide = d > 2
wide = wide | np.roll(wide, 1, 0) | np.roll(wide, 1, 1)
diff[wide] = [255, 0, 0]
panel = Image.new("RGB", (900, 318), (255, 255, 255))
draw = ImageDraw.Draw(panel)
for k, (title, image) in enumerate([("the lesson's program", program), ("ilumina (the equation of SPEC 1)", ours),
                                    ("pixels more than 2/255 apart", diff)]):
    draw.text((4 + 300 * k, 3), title, fill=(0, 0, 0))
    panel.paste(crop(image), (300 * k, 18))
panel.save("docs/images/lesson_specular.png")
EOF
echo "wrote docs/images/lesson_styles.png and docs/images/lesson_specular.png"
