sg_tool(sg-tfi SOURCES main.cpp DEPS sg::grid sg::block sg::io)
