install(FILES profiles.yaml topics.yaml DESTINATION ${MITORI_DATA_INSTALL_DIR}/qos)
