# rosdep keys that transmission_sim's package.xml uses and rosdistro's rosdep/python.yaml does not
# have (checked against ros/rosdistro master, 2026-12). Register once, then `rosdep install`:
#   echo "yaml file://$PWD/tools/rosdep.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-transmission-sim.list
#   rosdep update && rosdep install --from-paths . --ignore-src -y
python3-dask-distributed-pip:
  debian:
    pip:
      packages: [distributed]
  ubuntu:
    pip:
      packages: [distributed]
python3-foxglove-sdk-pip:
  debian:
    pip:
      packages: [foxglove-sdk]
  ubuntu:
    pip:
      packages: [foxglove-sdk]
python3-backports-zstd-pip:
  debian:
    pip:
      packages: [backports.zstd]
  ubuntu:
    pip:
      packages: [backports.zstd]
python3-mosqito-pip:
  debian:
    pip:
      packages: [mosqito]
  ubuntu:
    pip:
      packages: [mosqito]
python3-pythonfmu-pip:
  debian:
    pip:
      packages: [pythonfmu]
  ubuntu:
    pip:
      packages: [pythonfmu]
python3-pythonfmu3-pip:
  debian:
    pip:
      packages: [pythonfmu3]
  ubuntu:
    pip:
      packages: [pythonfmu3]
