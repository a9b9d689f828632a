# The Belmonte mapping job at reduced size for the test suite: the same
# field, fleet and plan logic, higher flights and small photos, a coarse
# truth. Field and sites are those of datasets/belmonte/mission.yaml.
name: belmonte_small
seed: 2011

field:
  name: Belmonte de Tajo vineyard
  boundary:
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
    resolution_px: [640, 480]
    focal_length_mm: 4.5
    sensor_size_mm: [6.17, 4.55]

fleet:
  - {id: av1, platform: hummingbird, altitude_m: 40, speed_mps: 5, takeoff: base_sw}
  - {id: av2, platform: hummingbird, altitude_m: 50, speed_mps: 5, takeoff: base_se}
  - {id: av3, platform: ar100,       altitude_m: 50, speed_mps: 5, takeoff: base_n}

grid:
  mode: footprint
  front_overlap: 0.6
  side_overlap: 0.4
  angle_deg: 0
  separation: altitude
  # Layers 10 m apart, as the mosaic tests were written for (with the
  # default vertical margin they are 12.2 m apart, and av3 flies at 64 m).
  vertical_margin_m: 0

simulation:
  controller: backstepping_fst
  wind: {speed_mps: 5, direction_deg: 300}

imaging: {truth_gsd_m: 0.05}
