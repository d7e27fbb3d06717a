sg_tool(sg-block SOURCES main.cpp DEPS sg::block sg::io)
