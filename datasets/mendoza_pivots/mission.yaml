# An irregular, non-convex (U-shaped) vineyard near Mendoza, Argentina
# (southern hemisphere, UTM 19S) with two no-fly zones, a well and a shed,
# read from a GeoJSON file.
name: mendoza_pivots
seed: 7

field:
  file: field.geojson   # boundary, no-fly zones (role: no_fly) and sites (points)

fleet:
  - {id: hb1, platform: hummingbird, altitude_m: 40, speed_mps: 6, batteries: 2, takeoff: gate_west}
  - {id: hb2, platform: hummingbird, altitude_m: 40, speed_mps: 6, batteries: 2, takeoff: gate_east}
  - {id: ar1, platform: ar100, altitude_m: 45, speed_mps: 6, batteries: 2, takeoff: gate_east, landing: gate_west}

grid:
  mode: footprint
  front_overlap: 0.6
  side_overlap: 0.6   # above 0.5, so photos overlap across the security strips and the map is one block
  angle_deg: auto
  separation: strips
