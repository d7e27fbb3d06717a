sg_tool(sg-info SOURCES main.cpp file_info.cpp DEPS sg::io nlohmann_json::nlohmann_json)
