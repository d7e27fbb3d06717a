sg_tool(sg-info SOURCES main.cpp file_info.cpp loops_info.cpp DEPS sg::io sg::grid
        nlohmann_json::nlohmann_json)
