<!--
  Replay of a recorded bag into a fresh estimator and model, in the namespace "replay" so
  that their outputs (/replay/estimator/..., /replay/model/...) sit beside the outputs
  recorded live (/estimator/..., /model/...) and can be compared.
    bifr launch bifr_bench replay.launch.xml bag:=bags/oscillatory_A robot_model:=A setup:=oscillatory
-->
<launch>
  <arg name="bag" description="the bag to replay"/>
  <arg name="setup" description="the test recorded in the bag: fixed or oscillatory"/>
  <arg name="robot_model" default="A" description="robot recorded in the bag: A or B"/>
  <arg name="config_file" default="$(find-pkg-share bifr_bench)/config/model_$(var robot_model).yaml"
       description="per-robot configuration"/>
  <arg name="mount" default="" description="the pendulum's mount the bag was recorded with: empty (the config's), rigid, spring or rod"/>
  <arg name="model_parameters" default="" description="fitted model YAML (empty: config_file)"/>
  <arg name="rate" default="1.0" description="replay speed factor"/>
  <arg name="wait_for_subscribers" default="3" description="play once the played topics have this many subscriptions (the estimator's: 3 in an oscillatory bag, 3 in a fixed one; add the recorder's if record:=true)"/>
  <arg name="record" default="false" description="record the replay to a bag"/>
  <arg name="record_bag" default="$(var bag)_replay" description="bag path when record:=true"/>

  <group>
    <push-ros-namespace namespace="replay"/>
    <node pkg="bifr_bench" exec="estimator" name="estimator" on_exit="shutdown">
      <param name="setup" value="$(var setup)"/>
      <param name="robot_model" value="$(var robot_model)"/>
      <param name="config_file" value="$(var config_file)"/>
      <param name="mount" value="$(var mount)"/>
      <remap from="load_cell/wrench" to="/load_cell/wrench"/>
      <remap from="pendulum/joint_states" to="/pendulum/joint_states"/>
      <remap from="mocap/markers" to="/mocap/markers"/>
      <remap from="stroboscope/frequency" to="/stroboscope/frequency"/>
    </node>
    <node pkg="bifr_bench" exec="model" name="model" on_exit="shutdown">
      <param name="robot_model" value="$(var robot_model)"/>
      <param name="config_file" value="$(var config_file)"/>
      <param name="model_parameters" value="$(var model_parameters)"/>
    </node>
  </group>
  <executable cmd="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr bag record -a -o $(var record_bag)" name="recorder" if="$(var record)"/>
  <executable cmd="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr bag play $(var bag) --rate $(var rate) --wait-for-subscribers $(var wait_for_subscribers)" name="player"/>
</launch>
