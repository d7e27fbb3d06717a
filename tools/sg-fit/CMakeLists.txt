sg_tool(sg-fit SOURCES main.cpp DEPS sg::fit sg::io)
