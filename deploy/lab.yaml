# The thesis lab, the whole system: the depth camera and the vision services on one PC, the arm
# and the hand controllers on machines of their own, and laptops that join to watch and record.
# The person's demonstration is watched (world -> depth_camera -> perception -> task_recognition),
# the task model it makes is planned (planner) and executed (executor -> arm, hand).
#
#   on each machine:  mitori launch lab.yaml            (its hostname picks its part)
#   on a laptop:      mitori deploy config lab.yaml --host laptop -o laptop.xml
#                     mitori record --all -o run.mcap --dds-config laptop.xml --domain 0
#   from anywhere:    mitori deploy check lab.yaml; mitori deploy verify lab.yaml --host laptop
#                     mitori launch lab.yaml --host arm-controller --dry-run   (what it would start)
#
# mitori has only simulated drivers so far: the demonstration world stands in for the person in
# front of the camera and the simulated robot cell for the physics the fingertips feel. Both run
# on the vision PC; with a real camera and real fingertip sensors they go (depth_camera.yaml's
# source and hand.yaml's driver change, and `mitori deploy check` says what then lacks a writer).
mitori_deployment: 1
name: lab
domain: 0
parts: square_peg
# The control loop (executor and arm on the arm controller, the hand on its own machine, the
# robot cell's fingertip contact) spans hosts, and every setpoint and state is judged by the age
# of its stamp: the lab's wired network keeps the clocks together with PTP (linuxptp: ptp4l and
# phc2sys on every controller).
clock_sync: ptp
dds:
  lease_duration_s: 5
  socket_receive_buffer: 10MB   # raise net.core.rmem_max to match (launch warns otherwise)
hosts:
  - name: vision-pc
    interface: enp3s0
    address: 192.168.10.11
    services:
      - {name: world, program: world, config: config/world.yaml}
      - {name: depth_camera, program: depth_camera, config: config/depth_camera.yaml}
      - {name: perception, program: perception, config: config/perception.yaml}
      - {name: task_recognition, program: task_recognition, config: config/task_recognition.yaml}
      - {name: planner, program: planner, config: config/planner.yaml}
      - {name: cell, program: sim_cell, config: config/sim_cell.yaml}
  - name: arm-controller
    interface: enp2s0
    address: 192.168.10.21
    services:
      # The control path: each loop on a core of its own, ahead of everything else on the machine.
      - name: arm
        program: arm
        config: config/arm.yaml
        cpu_affinity: [1]
        realtime_priority: 80
        restart: {policy: always, initial_delay_s: 0.2, max_delay_s: 2}
      - name: executor
        program: executor
        config: config/executor.yaml
        cpu_affinity: [2]
        realtime_priority: 75
        restart: {policy: always, initial_delay_s: 0.2, max_delay_s: 2}
  - name: hand-controller
    interface: eth0
    address: 192.168.10.31
    # Behind a switch that drops multicast: discovery goes by unicast to every address here.
    multicast: false
    services:
      - name: hand
        program: hand
        config: config/hand.yaml
        cpu_affinity: [1]
        realtime_priority: 80
        restart: {policy: always, initial_delay_s: 0.2, max_delay_s: 2}
  - name: laptop
    interface: wlan0
    address: 192.168.10.50
