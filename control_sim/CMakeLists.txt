add_library(fleetmap_control_sim
  battery.cc
  table_a1.cc
  controller.cc
  fleet_flight.cc
  frenet_serret.cc
  flight.cc
  quadrotor.cc
  simulation_options.cc
  sensors.cc
  trajectories.cc
  vehicle_loop.cc
  wind.cc
)
target_link_libraries(fleetmap_control_sim PUBLIC fleetmap_mission)
