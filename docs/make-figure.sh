#!/usr/bin/env bash
# Renders docs/images/box_fit.png, the README's picture: the demo's contact points (red: inliers, yellow: rejected
# outliers) over the superquadric fitted by pcd_fit_superquadric, drawn by pcl_viewer under Xvfb.
# Needs the demo's outputs (scripts/demo) and pcl-tools, xvfb, xauth, imagemagick (for `import`).
#
#   docs/make-figure.sh
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT/out/demo"
PATH="$ROOT/build/tools:$PATH"

# Inliers and outliers of the fit as ASCII, with a colour baked in (pcl_viewer's -fc gives one colour to all files).
pcd_fit_superquadric -q clean.pcd --support-plane 0,0,1,0 --inliers in.pcd --outliers out.pcd --encoding ascii \
  --mesh fit.vtk --json /dev/null
colour() {  # colour FILE RGB: turns the sampler's `label` field (U 4) of an ASCII PCD into a packed rgb field
  awk -v rgb="$2" '
    /^FIELDS/ { sub(/ label/, " rgb"); print; next }
    data { $4 = rgb; print; next } { print } /^DATA/ { data = 1 }' "$1"
}
colour in.pcd $((0xE02020)) > in_rgb.pcd
colour out.pcd $((0xFFD000)) > out_rgb.pcd

# pcl_viewer has no screenshot option: run it in a virtual display and grab the screen.
cat > shot.sh <<'SHOT'
pcl_viewer "$@" > viewer.log 2>&1 &
sleep 6
import -window root box_fit.png
kill $!
SHOT
xvfb-run -a -s "-screen 0 900x640x24" bash shot.sh \
  fit.vtk in_rgb.pcd out_rgb.pcd -ps 9 -ps 9 -shading gouraud -bc 0.22,0.24,0.3 \
  -cam 0.01,5/0,0,0.012/0.15,-0.17,0.14/0,0,1/0.6/900,640/0,0
convert box_fit.png -crop 640x420+130+110 +repage "$ROOT/docs/images/box_fit.png"
echo "wrote docs/images/box_fit.png"
