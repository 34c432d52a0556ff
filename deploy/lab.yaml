# The thesis lab: the depth camera and vision on one PC, the arm controller and the hand
# controller on machines of their own, and laptops that join to watch and record.
#
#   on each machine:  mitori launch lab.yaml            (its hostname picks its part)
#   on a laptop:      mitori deploy config lab.yaml --host laptop -o laptop.xml
#                     mitori record --all -o run.mcap --dds-config laptop.xml --domain 0
#   from anywhere:    mitori deploy verify lab.yaml --host laptop
#
# Until the observation and execution services exist, the controllers run frame monitors
# (they receive the depth frames across the network and report rate and loss), so the
# deployment can be tried end to end today.
mitori_deployment: 1
name: lab
domain: 0
dds:
  lease_duration_s: 5
  socket_receive_buffer: 10MB   # raise net.core.rmem_max to match (launch warns otherwise)
hosts:
  - name: vision-pc
    interface: enp3s0
    address: 192.168.10.11
    services:
      - name: camera
        program: frame_source
        config: config/frame_source.yaml
  - name: arm-controller
    interface: enp2s0
    address: 192.168.10.21
    services:
      - name: arm_monitor
        program: frame_monitor
        config: config/frame_monitor.yaml
        # The control path: its own core, ahead of everything else on the machine.
        cpu_affinity: [1]
        realtime_priority: 80
        restart: {policy: always, initial_delay_s: 0.2, max_delay_s: 2}
  - name: hand-controller
    interface: eth0
    address: 192.168.10.31
    # Behind a switch that drops multicast: discovery goes by unicast to every address here.
    multicast: false
    services:
      - name: hand_monitor
        program: frame_monitor
        config: config/frame_monitor.yaml
        realtime_priority: 70
  - name: laptop
    interface: wlan0
    address: 192.168.10.50
