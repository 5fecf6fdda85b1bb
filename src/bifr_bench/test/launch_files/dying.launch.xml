<!-- Test fixture: a process and a node fail at once (exit codes 3 and 1), one process
     ignores SIGINT, one node runs. -->
<launch>
  <executable name="crasher" output="screen"
              cmd="python3 -u -c 'import sys; print(&quot;failing&quot;); sys.exit(3)'"/>
  <executable name="stubborn" output="screen"
              cmd="python3 -u -c 'import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); print(&quot;ignoring SIGINT&quot;); time.sleep(600)'"/>
  <node pkg="bifr_bench" exec="msg_probe" name="broken" output="screen"
        args="receive no_such_pkg/msg/Nothing /unused"/>
  <node pkg="bifr_bench" exec="msg_probe" name="survivor" output="screen"
        args="receive std_msgs/msg/String /unused --count 1000000"/>
</launch>
