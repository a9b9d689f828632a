# A 6 ha field whose home site has a no-fly zone (a farmyard) between it and
# the field, flown by two vehicles on two packs each: each needs both.
name: zone_by_home
seed: 16
field:
  boundary:
    - [40.1890, -3.4840]
    - [40.1890, -3.4805]
    - [40.1908, -3.4805]
    - [40.1908, -3.4840]
  no_fly:
    - name: farmyard
      boundary: [[40.18880, -3.48440], [40.18880, -3.48360], [40.18930, -3.48360], [40.18930, -3.48440]]
  sites:
    - {name: home, position: [40.1886, -3.4849]}
fleet:
  - {id: q1, platform: hummingbird, altitude_m: 20, speed_mps: 5, batteries: 2, takeoff: home}
  - {id: q2, platform: hummingbird, altitude_m: 20, speed_mps: 5, batteries: 2, takeoff: home}
grid:
  separation: altitude
simulation:
  wind: {speed_mps: 4, direction_deg: 250}
