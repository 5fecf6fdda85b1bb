<!--
  The oscillatory test on the real bench: the hinge encoder on a serial port (encoder_source:=daqmx for a counter input), the markers from
  OptiTrack Motive over NatNet, the stroboscope read by the operator (bifr strobe 6.02). The
  same topics as oscillatory_test.launch.xml, so the estimator, model, recorder and report run
  unchanged. Every instrument's settings come from the config file's sensors section
  (docs/instruments.md); no virtual bench runs.
    bifr launch bifr_bench lab_oscillatory_test.launch.xml robot_model:=A config_file:=my_bench.yaml record:=true
-->
<launch>
  <arg name="robot_model" default="A" description="robot on the bench: A (two wings) or B (four wings)"/>
  <arg name="config_file" default="$(find-pkg-share bifr_bench)/config/model_$(var robot_model).yaml"
       description="per-robot configuration, with the instruments' settings in its sensors section"/>
  <arg name="load_cell_source" default="daqmx" description="the load cell's source: daqmx (or sim, csv)"/>
  <arg name="encoder_source" default="serial" description="the encoder's source: serial or daqmx (or sim, csv)"/>
  <arg name="mocap_source" default="natnet" description="the tracker's source: natnet (or sim, csv)"/>
  <arg name="stroboscope_source" default="manual" description="the stroboscope's source: manual or serial (or sim, csv)"/>
  <arg name="tare_window" default="1.0" description="window of each load-cell zero, s"/>
  <arg name="record" default="false" description="record every topic to a bag"/>
  <arg name="view" default="false" description="serve every topic to Foxglove for live plots (bifr view)"/>
  <arg name="view_port" default="8765" description="WebSocket port of the live view when view:=true"/>
  <arg name="bag" default="lab_oscillatory_test_$(var robot_model)" description="bag path when record:=true"/>

  <include file="$(find-pkg-share bifr_bench)/launch/bench.launch.xml">
    <arg name="setup" value="oscillatory"/>
    <arg name="robot_model" value="$(var robot_model)"/>
    <arg name="config_file" value="$(var config_file)"/>
    <arg name="virtual_bench" value="false"/>
    <arg name="load_cell_source" value="$(var load_cell_source)"/>
    <arg name="pendulum_source" value="$(var encoder_source)"/>
    <arg name="mocap_source" value="$(var mocap_source)"/>
    <arg name="stroboscope_source" value="$(var stroboscope_source)"/>
    <arg name="tare_window" value="$(var tare_window)"/>
    <arg name="load_cell" value="false"/>
    <arg name="pendulum" value="true"/>
  </include>
  <executable cmd="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr bag record -a -o $(var bag)" name="recorder" if="$(var record)"/>
  <executable cmd="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr view --port $(var view_port)" name="view" if="$(var view)"/>
</launch>
