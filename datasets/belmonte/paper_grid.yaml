# Field 1 of Barrientos et al. (J. Field Robotics 2011): the vineyard at
# Belmonte de Tajo, Madrid (centre 40°11'24.68"N 3°28'56.09"W), about
# 327 x 195 m, surveyed by two AscTec Hummingbirds and one AirRobot AR100,
# on the paper's own 10 x 10 grid (Tables II and VI). Its photos leave gaps
# between them, as the paper's did; mission.yaml is the mapping job.
name: belmonte_paper_grid
seed: 2011
# The seed's field 1: the report shows the paper's figures beside fleetmap's.
paper_reference: belmonte

field:
  name: Belmonte de Tajo vineyard
  boundary:            # [lat, lon], WGS84 degrees
    - [40.1896710, -3.4841672]
    - [40.1893108, -3.4827580]
    - [40.1894009, -3.4814076]
    - [40.1899412, -3.4803272]
    - [40.1910670, -3.4808204]
    - [40.1910670, -3.4819360]
    - [40.1903465, -3.4822296]
    - [40.1906617, -3.4836975]
    - [40.1902564, -3.4841672]
  sites:
    - {name: base_sw, position: [40.1895810, -3.4843081]}
    - {name: base_se, position: [40.1892027, -3.4812314]}
    - {name: base_n,  position: [40.1911570, -3.4814076]}

cameras:
  default:
    resolution_px: [1280, 960]
    focal_length_mm: 4.5
    sensor_size_mm: [6.17, 4.55]

fleet:                 # the paper's fleet (§5.2, Table V)
  - {id: av1, platform: hummingbird, altitude_m: 20, speed_mps: 5, takeoff: base_sw}
  - {id: av2, platform: hummingbird, altitude_m: 30, speed_mps: 5, takeoff: base_se}
  - {id: av3, platform: ar100,       altitude_m: 30, speed_mps: 5, takeoff: base_n}

grid:                  # the paper's 10 x 10 sampling with security strips
  mode: fixed
  rows: 10
  cols: 10
  angle_deg: 0         # axis-aligned, as in the paper
  separation: strips

simulation:
  controller: backstepping_fst
  wind: {speed_mps: 5, direction_deg: 300}
