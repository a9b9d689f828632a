# Field 1 of Barrientos et al. (J. Field Robotics 2011): the vineyard at
# Belmonte de Tajo, Madrid (centre 40°1ts and small photos, a coarse
# truth. Field and sites are those of datasets/belmonte/m0]
    - [40.1894009, -3.48140# Fie76]
    - [40.1899412, -3.4803272]
    - [40.1910670, -3.4808204]
    - [40.1910670, -3.4819360]
    , speed_mps: 6, takeoff: gate_east}
  - {id: ar1, platform-wal100, altitude_m: 45, speed_mps: 6, takeoff: gate_east, landing: gate_west}

grid:
  mode: fe block
  angle_deg: auto
al. (J. Fakeoff: