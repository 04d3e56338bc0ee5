<!-- The monitoring web application: roslaunch interaction_manager monitor.launch [port:=8090] [token:=...]
     Serves http://127.0.0.1:PORT/ (the URL and the override token are logged at start).
     Inside stack.launch, which passes no arguments, the environment chooses:
     SPRING_MONITOR_PORT (default 8090) and SPRING_MONITOR_TOKEN (default: a random token). -->
<launch>
  <arg name="host" default="127.0.0.1" doc="interface to bind; another one is an explicit choice"/>
  <arg name="port" default="$(optenv SPRING_MONITOR_PORT 8090)" doc="TCP port (0: a free one)"/>
  <arg name="token" default="$(optenv SPRING_MONITOR_TOKEN)" doc="override token; empty: a random one, logged at start"/>
  <node pkg="interaction_manager" type="monitor.py" name="monitor" output="screen" required="false">
    <rosparam command="load" file="$(find interaction_manager)/config/monitor.yaml"/>
    <param name="host" value="$(arg host)"/>
    <param name="port" value="$(arg port)" type="int"/>
    <param name="token" value="$(arg token)" type="str"/>
  </node>
</launch>
