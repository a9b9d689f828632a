# A large (69 ha) cereal field in La Mancha, Spain, with an irrigation pond,
# read from a KML file: the scale test.
name: lamancha_large
seed: 11

field:
  file: field.kml

platforms:
  hummingbird_xl:          # a Hummingbird with a bigger battery
    base: hummingbird
    autonomy_min: 30
    physics: {battery_wh: 28}

fleet:
  - {id: u1, platform: hummingbird_xl, altitude_m: 60, speed_mps: 8, batteries: 2, takeoff: farmhouse}
  - {id: u2, platform: hummingbird_xl, altitude_m: 60, speed_mps: 8, batteries: 2, takeoff: farmhouse}
  - {id: u3, platform: ar100, altitude_m: 60, speed_mps: 8, batteries: 2, takeoff: north_track}
  - {id: u4, platform: ar100, altitude_m: 60, speed_mps: 8, batteries: 2, takeoff: north_track}
  - {id: u5, platform: hummingbird, altitude_m: 60, speed_mps: 8, batteries: 2, takeoff: farmhouse}

grid:
  mode: footprint
  separation: altitude
