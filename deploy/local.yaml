# Every mitori service on one machine, over loopback only: nothing leaves the machine.
# The smallest deployment: `mitori launch deploy/local.yaml --host local` (a frame source and a
# frame monitor). The README's main job runs observation.yaml and execution.yaml.
mitori_deployment: 1
name: local
domain: 0
hosts:
  - name: local
    interface: lo
    address: 127.0.0.1
    # lo cannot do multicast: the processes find each other by unicast on 127.0.0.1.
    multicast: false
    services:
      - name: camera
        program: frame_source
        config: config/frame_source.yaml
      - name: frame_monitor
        program: frame_monitor
        config: config/frame_monitor.yaml
