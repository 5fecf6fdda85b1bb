<!-- Test fixture: an experiment-like file that records its topic into a bag on request. -->
<launch>
  <arg name="record" default="false" description="record /chatter into a bag"/>
  <arg name="bag" default="chatter_bag" description="the bag directory to create"/>
  <let name="bifr" value="$(find-pkg-prefix bifr_bench)/lib/bifr_bench/bifr"/>
  <executable name="talker" output="screen"
              cmd="$(var bifr) topic pub /chatter std_msgs/msg/String '{data: hi}' --rate 50"/>
  <executable name="recorder" output="screen" if="$(var record)"
              cmd="$(var bifr) bag record -o $(var bag) /chatter"/>
</launch>
