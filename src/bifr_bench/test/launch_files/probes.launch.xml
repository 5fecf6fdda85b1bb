<!-- Test fixture: two probe nodes in a namespace and a plain executable. -->
<launch>
  <arg name="topic" default="chatter" description="topic the probes use, relative"/>
  <arg name="model" default="A" description="robot model">
    <choice value="A"/>
    <choice value="B"/>
  </arg>
  <arg name="with_talker" default="true"/>
  <let name="greeting" value="hello from $(var model)"/>
  <!-- A substitution's value is one argument, spaces and all (ros2 launch splits the
       literal text only); a quote around a substitution would be an error. -->
  <let name="talk" value="print(&quot;$(var greeting)&quot;); import time; time.sleep(600)"/>
  <group>
    <push-ros-namespace namespace="bench"/>
    <node pkg="bifr_bench" exec="msg_probe" name="listener" output="screen"
          args="receive std_msgs/msg/String $(var topic) --count 1000000">
      <param name="robot_model" value="$(var model)"/>
      <param from="$(dirname)/params.yaml"/>
      <remap from="chatter" to="talk"/>
    </node>
  </group>
  <executable cmd="python3 -u -c 'import time; print(&quot;ticker up&quot;); time.sleep(600)'"
              name="ticker" output="screen"/>
  <executable if="$(var with_talker)" name="talker" output="screen"
              cmd="python3 -u -c $(var talk)"/>
</launch>
