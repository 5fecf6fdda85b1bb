rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 26078114773
  files:
  - duration:
      nanoseconds: 26078114773
    message_count: 31533
    path: fixed_A_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797933081341274310
  message_count: 31533
  relative_file_paths:
  - fixed_A_0.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1797933081341274310
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 154
    topic_metadata:
      name: /diagnostics
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: diagnostic_msgs/msg/DiagnosticArray
      type_description_hash: 
        RIHS01_5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e
  - message_count: 23689
    topic_metadata:
      name: /load_cell/wrench
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: geometry_msgs/msg/WrenchStamped
      type_description_hash: 
        RIHS01_8dc3deaf06b2ab281f9f9a742a8961c328ca7cec16e3fd6586d3a5c83fa78f77
  - message_count: 3
    topic_metadata:
      name: /load_cell/zero
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/LoadCellZero
      type_description_hash: 
        RIHS01_445a9a86e801b8f1a453bd1333f22ddfe8298f32ad419d76e67e6da30f296cc6
  - message_count: 22
    topic_metadata:
      name: /estimator/cycles
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/CycleKinematics
      type_description_hash: 
        RIHS01_b8ae0661d9a5aacf8b06e9838846ed2328b54962c2ed72dac29b997a97639f6a
  - message_count: 0
    topic_metadata:
      name: /estimator/delta_v
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/VibrationVelocity
      type_description_hash: 
        RIHS01_f09da6ae6e19dbe7ddda42f5b99dd279bdc37805b82cb14a1b31b6dd0292b3ff
  - message_count: 15
    topic_metadata:
      name: /estimator/mean_thrust
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/MeanThrust
      type_description_hash: 
        RIHS01_8a96ba856acd729efa82eb5f7c6d95f1de90124a4d5bf702d8d00c9ffe462daa
  - message_count: 5072
    topic_metadata:
      name: /mocap/markers
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/MarkerFrame
      type_description_hash: 
        RIHS01_47849004849f7f998feb87c76e8f698ec30886ab2fd6de5e7fc7a3e5088a7a64
  - message_count: 2506
    topic_metadata:
      name: /bench/state
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/BenchState
      type_description_hash: 
        RIHS01_902cdfdbda7bb1966db1afe7835221584d060edcb67af03f5a5868f3e96d3375
  - message_count: 50
    topic_metadata:
      name: /stroboscope/frequency
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/StroboscopeFrequency
      type_description_hash: 
        RIHS01_93601c563ca739331870fdf945a9e414f8aedee2f3c612c23f081a79adc65202
  - message_count: 22
    topic_metadata:
      name: /model/prediction
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 854775807
          sec: 9223372036
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 854775807
          sec: 9223372036
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 854775807
          sec: 9223372036
        reliability: reliable
      serialization_format: cdr
      type: bifr_msgs/msg/CyclePrediction
      type_description_hash: 
        RIHS01_4f9d0532a76512230cd735a14444a10776be7e6f8b22b9a0a88cb8180a6a1a05
  version: 9
