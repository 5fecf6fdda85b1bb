<!--
  The bench's node graph for one test: the virtual bench (or none, for lab files), the four
  sensors, the estimator and the model. Included by fixed_test and oscillatory_test.
-->
<launch>
  <arg name="setup" description="the test: fixed (load cell) or oscillatory (pendulum)"/>
  <arg name="robot_model" default="A" description="robot on the bench: A (two wings) or B (four wings)"/>
  <arg name="frequency" default="6.0" description="flapping frequency after spin-up, Hz"/>
  <arg name="source" default="sim" description="sensor source: sim (virtual bench) or csv (lab files)"/>
  <arg name="load_cell_source" default="$(var source)" description="the load cell's source: sim, csv or daqmx"/>
  <arg name="pendulum_source" default="$(var source)" description="the encoder's source: sim, csv, serial or daqmx"/>
  <arg name="mocap_source" default="$(var source)" description="the tracker's source: sim, csv or natnet"/>
  <arg name="stroboscope_source" default="$(var source)" description="the stroboscope's source: sim, csv, manual or serial"/>
  <arg name="config_file" default="$(find-pkg-share bifr_bench)/config/model_$(var robot_model).yaml"
       description="per-robot configuration: robot, bench, aerodynamics and sensor settings"/>
  <arg name="mount" default="" description="rigid, spring or rod: overrides the config's bench.mount (empty: the config's)"/>
  <arg name="model_parameters" default="" description="fitted model YAML for the model node (empty: config_file)"/>
  <arg name="seed" default="0" description="seed of the virtual bench and the sensor noise"/>
  <arg name="tare_window" default="1.0" description="window of each load-cell zero, s (bifr experiments derives it from the run's length)"/>
  <arg name="duration" default="0.0" description="bench time after which bench_sim stops, s (0: run until stopped)"/>
  <arg name="time_scale" default="1.0" description="bench seconds per wall second"/>
  <arg name="autostart" default="true" description="start the motor after the config's start_delay (false: call /bench_sim/start_motor)"/>
  <arg name="load_cell" default="true" description="start the load cell (the fixed test's sensor)"/>
  <arg name="pendulum" default="true" description="start the pendulum encoder (the oscillatory test's sensor)"/>
  <arg name="virtual_bench" default="true" description="start bench_sim (false with source:=csv)"/>
  <arg name="load_cell_file" default="" description="LabVIEW load-cell export (source:=csv)"/>
  <arg name="encoder_file" default="" description="encoder export time,angle (source:=csv)"/>
  <arg name="mocap_file" default="" description="motion-capture export time,marker_id,x,y,z (source:=csv)"/>
  <arg name="stroboscope_file" default="" description="stroboscope readings time,frequency (source:=csv)"/>

  <node pkg="bifr_bench" exec="bench_sim" name="bench_sim" on_exit="shutdown" if="$(var virtual_bench)">
    <param name="setup" value="$(var setup)"/>
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="frequency" value="$(var frequency)"/>
    <param name="duration" value="$(var duration)"/>
    <param name="time_scale" value="$(var time_scale)"/>
    <param name="autostart" value="$(var autostart)"/>
    <param name="mount" value="$(var mount)"/>
  </node>

  <node pkg="bifr_bench" exec="load_cell" name="load_cell" on_exit="shutdown" if="$(var load_cell)">
    <param name="source" value="$(var load_cell_source)"/>
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="csv_file" value="$(var load_cell_file)"/>
    <param name="seed" value="$(var seed)"/>
    <param name="tare_window" value="$(var tare_window)"/>
  </node>

  <node pkg="bifr_bench" exec="pendulum" name="pendulum" on_exit="shutdown" if="$(var pendulum)">
    <param name="source" value="$(var pendulum_source)"/>
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="csv_file" value="$(var encoder_file)"/>
    <param name="seed" value="$(var seed)"/>
  </node>

  <node pkg="bifr_bench" exec="mocap" name="mocap" on_exit="shutdown">
    <param name="source" value="$(var mocap_source)"/>
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="csv_file" value="$(var mocap_file)"/>
    <param name="seed" value="$(var seed)"/>
  </node>

  <node pkg="bifr_bench" exec="stroboscope" name="stroboscope" on_exit="shutdown">
    <param name="source" value="$(var stroboscope_source)"/>
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="csv_file" value="$(var stroboscope_file)"/>
    <param name="seed" value="$(var seed)"/>
  </node>

  <node pkg="bifr_bench" exec="estimator" name="estimator" on_exit="shutdown">
    <param name="setup" value="$(var setup)"/>
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="mount" value="$(var mount)"/>
  </node>

  <node pkg="bifr_bench" exec="model" name="model" on_exit="shutdown">
    <param name="robot_model" value="$(var robot_model)"/>
    <param name="config_file" value="$(var config_file)"/>
    <param name="model_parameters" value="$(var model_parameters)"/>
  </node>
</launch>
