sg_tool(sg-import SOURCES main.cpp DEPS sg::cad sg::io nlohmann_json::nlohmann_json)
