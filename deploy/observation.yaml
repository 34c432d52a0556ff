# The observation pipeline of thesis chapter 3 on one machine, over loopback: the simulated
# world plays a person's demonstration, the simulated depth camera watches it, perception
# finds the poses and task recognition turns them into contact states and a task model.
#   mitori launch deploy/observation.yaml --host local
mitori_deployment: 1
name: observation
domain: 0
parts: square_peg      # the part pair every service uses: a pair of models/ or a folder (relative to this file)
hosts:
  - name: local
    interface: lo
    address: 127.0.0.1
    multicast: false
    services:
      - {name: world, program: world, config: config/world.yaml}
      - {name: depth_camera, program: depth_camera, config: config/depth_camera.yaml}
      - {name: perception, program: perception, config: config/perception.yaml}
      - {name: task_recognition, program: task_recognition, config: config/task_recognition.yaml}
