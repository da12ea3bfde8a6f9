"""heliest's real-data tools: log importers (PX4 ULog, ROS 2 bags) writing the sensor CSV version 2,
noise identification (Allan deviation) and magnetometer calibration. One module per job; the
executables in tools/ are thin wrappers around each module's main()."""
