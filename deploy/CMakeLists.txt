install(FILES local.yaml lab.yaml observation.yaml README.md DESTINATION ${MITORI_DATA_INSTALL_DIR}/deploy)
install(FILES cyclone/loopback.xml DESTINATION ${MITORI_DATA_INSTALL_DIR}/deploy/cyclone)
install(FILES config/frame_source.yaml config/frame_monitor.yaml config/world.yaml
        config/depth_camera.yaml config/perception.yaml config/task_recognition.yaml
        config/arm.yaml config/hand.yaml config/executor.yaml
        DESTINATION ${MITORI_DATA_INSTALL_DIR}/deploy/config)
install(FILES execution.yaml DESTINATION ${MITORI_DATA_INSTALL_DIR}/deploy)
install(FILES config/planner.yaml config/sim_cell.yaml config/calibration.yaml config/cell.yaml DESTINATION ${MITORI_DATA_INSTALL_DIR}/deploy/config)
# Tab completion of the mitori CLI (bash-completion loads it by the command's name).
install(FILES completion/mitori.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME mitori)
