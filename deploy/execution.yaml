# The execution of thesis chapter 5 on one machine, over loopback: the planner turns the task
# model (from deploy/observation.yaml's task recognition, latched) into sub-skills, the
# executor runs them against the arm and the hand, and the world's robot cell gives the
# contact forces the fingertips feel.
#   mitori launch deploy/execution.yaml --host local
mitori_deployment: 1
name: execution
domain: 0
parts: square_peg      # the part pair every service uses: a pair of models/ or a folder (relative to this file)
# The task model comes from deploy/observation.yaml's task recognition (latched).
external_topics: [task_model]
hosts:
  - name: local
    interface: lo
    address: 127.0.0.1
    multicast: false
    services:
      - {name: cell, program: sim_cell, config: config/sim_cell.yaml}
      - {name: arm, program: arm, config: config/arm.yaml}
      - {name: hand, program: hand, config: config/hand.yaml}
      - {name: executor, program: executor, config: config/executor.yaml}
      - {name: planner, program: planner, config: config/planner.yaml}
