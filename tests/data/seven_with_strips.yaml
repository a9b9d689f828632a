# Seven vehicles on an 18 ha field, kept apart by security strips, in wind.
name: seven_with_strips
seed: 7
field:
  boundary:
    - [40.2000, -3.4900]
    - [40.2000, -3.4830]
    - [40.2027, -3.4830]
    - [40.2027, -3.4900]
  sites:
    - {name: s1, position: [40.1997, -3.4895]}
    - {name: s2, position: [40.1997, -3.4885]}
    - {name: s3, position: [40.1997, -3.4875]}
    - {name: s4, position: [40.1997, -3.4865]}
    - {name: s5, position: [40.1997, -3.4855]}
    - {name: s6, position: [40.1997, -3.4845]}
    - {name: s7, position: [40.1997, -3.4835]}
fleet:
  - {id: v1, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s1}
  - {id: v2, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s2}
  - {id: v3, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s3}
  - {id: v4, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s4}
  - {id: v5, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s5}
  - {id: v6, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s6}
  - {id: v7, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: s7}
grid:
  separation: strips
simulation:
  wind: {speed_mps: 5, direction_deg: 300}
