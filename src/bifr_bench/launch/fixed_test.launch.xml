<!--
  The fixed test: the robot clamped to the load cell. Mean thrust from the load cell.
    bifr launch bifr_bench fixed_test.launch.xml robot_model:=B frequency:=8.0
  record:=true also records every topic to the bag at bag:=PATH.
  view:=true serves every topic to Foxglove for live plots (bifr view; docs/foxglove_layout.json).
-->
<launch>
  <arg name="robot_model" default="A" description="robot on the bench: A (two wings) or B (four wings)"/>
  <arg name="frequency" default="6.0" description="flapping frequency after spin-up, Hz"/>
  <arg name="source" default="sim" description="sensor source: sim (virtual bench) or csv (lab files)"/>
  <arg name="config_file" default="$(find-pkg-share bifr_bench)/config/model_$(var robot_model).yaml"
       description="per-robot configuration"/>
  <arg name="mount" default="" description="the pendulum's mount (no effect on the fixed test; accepted so that one argument list serves both tests)"/>
  <arg name="seed" default="0" description="seed of the virtual bench and the sensor noise"/>
  <arg name="tare_window" default="1.0" description="window of each load-cell zero, s (bifr experiments derives it from the run's length)"/>
  <arg name="duration" default="0.0" description="bench time after which bench_sim stops, s (0: until stopped)"/>
  <arg name="autostart" default="true" description="start the motor after the rest (false: call /bench_sim/start_motor)"/>
  <arg name="record" default="false" description="record every topic to a bag"/>
  <arg name="view" default="false" description="serve every topic to Foxglove for live plots (bifr view)"/>
  <arg name="view_port" default="8765" description="WebSocket port of the live view when view:=true"/>
  <arg name="bag" default="fixed_test_$(var robot_model)" description="bag path when record:=true"/>

  <!-- The include sees every argument above (ros2 launch and bifr launch alike: an included
       file's <arg> keeps a value already set), so only what differs is passed. -->
  <include file="$(find-pkg-share bifr_bench)/launch/bench.launch.xml">
    <arg name="setup" value="fixed"/>
    <arg name="pendulum" value="false"/>
  </include>
  <executable cmd="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr bag record -a -o $(var bag)" name="recorder" if="$(var record)"/>
  <executable cmd="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr view --port $(var view_port)" name="view" if="$(var view)"/>
</launch>
