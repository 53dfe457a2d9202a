# One colcon package builds both halves, so that a plain `colcon build` in a workspace that holds this
# repository finds everything: colcon stops crawling at the first package.xml it meets (this one)
# and never sees msg_defs/ on its own. msg_defs/ is added as a subdirectory (its own CMake project
# and package.xml, installed as the interface package transmission_sim_msgs into this package's
# prefix), the Python package is installed with ament_cmake_python, and the executables that
# setup.py declares as console scripts are written here (`ros2 run transmission_sim NAME`).
# setup.py stays for pip installs of the Python package alone.
cmake_minimum_required(VERSION 3.19)  # file(CHMOD)
project(transmission_sim)

find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)

# ON (default): msg_defs is built here, for a plain `colcon build` of a workspace. OFF: msg_defs is
# a package of its own (`colcon build --base-paths . msg_defs`, what `make setup` does: its venv
# lives inside this source tree, where CMake refuses the interface include paths rosidl exports).
option(TRANSMISSION_SIM_MSGS "build the interface package msg_defs (transmission_sim_msgs) here" ON)
if(TRANSMISSION_SIM_MSGS)
  add_subdirectory(msg_defs)
endif()

ament_python_install_package(${PROJECT_NAME})

set(_entry_points driveline_integrator engine_excitation housing_estimator recorder tcu_controller tcu_replay)  # setup.py NODES
foreach(_node ${_entry_points})
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/scripts/${_node}"
    "#!${Python3_EXECUTABLE}\nimport sys\nfrom transmission_sim.nodes.${_node} import main\nif __name__ == \"__main__\":\n    sys.exit(main())\n")
endforeach()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/scripts/transmission-sim"
  "#!${Python3_EXECUTABLE}\nimport sys\nfrom transmission_sim.cli import main\nif __name__ == \"__main__\":  # the sweep's spawned workers import this file as __mp_main__\n    sys.exit(main())\n")
foreach(_script ${_entry_points} transmission-sim)
  # executable where they are written: a --symlink-install links to them rather than copying
  file(CHMOD "${CMAKE_CURRENT_BINARY_DIR}/scripts/${_script}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
       GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/scripts/${_script}" DESTINATION lib/${PROJECT_NAME})
endforeach()
install(DIRECTORY config launch DESTINATION share/${PROJECT_NAME})

ament_package()
