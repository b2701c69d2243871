# Module toolpath: tool, strategies, tool-axis policies, reachability, linking, 3-axis drop, face roughing (Eigen only).
helicam_module(toolpath
  SOURCES tool.cpp toolpath.cpp reachability.cpp strategy.cpp
          tool_axis.cpp linking.cpp plan.cpp drop_cutter.cpp rough.cpp
  PUBLIC_DEPS helicam::surface)
