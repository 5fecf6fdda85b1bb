<!-- Test fixture: the launch shuts down when its first process ends (on_exit="shutdown"). -->
<launch>
  <executable name="quiet" output="log"
              cmd="python3 -u -c 'import time; print(&quot;to the log only&quot;); time.sleep(600)'"/>
  <executable name="short" output="screen" on_exit="shutdown"
              cmd="python3 -u -c 'import time; time.sleep(1); print(&quot;done&quot;)'"/>
</launch>
