# Clouds a fit must not trust, for the fit-quality tests (sourced by fit_superquadric_quality.sh and fit_plane_quality.sh).
# Each writes an ASCII PCD (x y z) to the file named by its last argument; awk's srand makes them deterministic.

# pcd_header WIDTH HEIGHT
pcd_header() {
  printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\nHEIGHT %d\n' "$1" "$2"
  printf 'VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n' $(($1 * $2))
}

# volume_cloud N FILE: N points uniform in a 100 x 60 x 40 mm box (a cloud that fills a volume).
volume_cloud() {
  { pcd_header "$1" 1
    awk -v n="$1" 'BEGIN { srand(5); for (i = 0; i < n; ++i) printf "%.6f %.6f %.6f\n", 0.1 * rand(), 0.06 * rand(), 0.04 * rand() }'
  } > "$2"
}

# room_scan FILE [room|object [COLS ROWS]]: an organised depth scan (default 640 x 480 = 307 200 points) in the
# camera's frame (camera at the origin, as range images are), from 1.2 m above the floor of a 5 x 4 x 2.6 m room
# (floor, ceiling, walls) with a 1 x 1 x 0.75 m box 1.5 m ahead; 60 x 45 degree field of view, 2 mm noise. With
# "object", only the box is scanned (rays that miss it give NaN).
room_scan() {
  local only_object=0 cols=${3:-640} rows=${4:-480}
  [ "${2:-room}" = object ] && only_object=1
  { pcd_header "$cols" "$rows"
    awk -v only_object=$only_object -v C="$cols" -v R="$rows" 'function hit_box(lo0, lo1, lo2, hi0, hi1, hi2,   t0, t1, a, b, k, lo, hi, o, d) {
           t0 = 0; t1 = 1e30
           for (k = 0; k < 3; ++k) {
             lo = (k == 0 ? lo0 : k == 1 ? lo1 : lo2); hi = (k == 0 ? hi0 : k == 1 ? hi1 : hi2)
             o = O[k]; d = D[k]
             if (d == 0) { if (o < lo || o > hi) return 1e30; continue }
             a = (lo - o) / d; b = (hi - o) / d
             if (a > b) { tmp = a; a = b; b = tmp }
             if (a > t0) t0 = a; if (b < t1) t1 = b
           }
           return (t0 <= t1 && t0 > 0) ? t0 : 1e30
         }
         function wall(k, lo, hi) { if (D[k] > 0) return (hi - O[k]) / D[k]; if (D[k] < 0) return (lo - O[k]) / D[k]; return 1e30 }
         function noise() { return 0.002 * (rand() + rand() + rand() - 1.5) * 2 }
         BEGIN {
           srand(7); O[0] = 0; O[1] = 0; O[2] = 1.2; pi = atan2(0, -1)
           for (r = 0; r < R; ++r) for (c = 0; c < C; ++c) {
             yaw = (c - (C - 1) / 2) / C * 60 * pi / 180; pitch = -(r - (R - 1) / 2) / R * 45 * pi / 180 - 0.3
             D[0] = cos(pitch) * cos(yaw); D[1] = cos(pitch) * sin(yaw); D[2] = sin(pitch)
             t = wall(0, -1, 4); u = wall(1, -2, 2); if (u < t) t = u; u = wall(2, 0, 2.6); if (u < t) t = u
             u = hit_box(1.5, -0.5, 0, 2.5, 0.5, 0.75)
             if (only_object && u == 1e30) { print "nan nan nan"; continue }
             if (u < t) t = u
             printf "%.5f %.5f %.5f\n", t * D[0] + noise(), t * D[1] + noise(), t * D[2] + noise()
           }
         }'
  } > "$1"
}
