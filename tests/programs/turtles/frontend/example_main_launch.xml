<launch>
  <let name="background_r" value="200"/>
  <include file="$(dirname)/example_substitutions_launch.xml">
    <let name="turtlesim_ns" value="turtlesim2"/>
    <let name="use_provided_red" value="True"/>
    <let name="new_background_r" value="$(var background_r)"/>
  </include>
</launch>
