// Writes a plate with a round hole (40 x 40 x 4, hole radius 8 at the centre) as STEP:
// bench_block_shapes OUT.step. For bench/block/holes.sh (O-grid against four blocks).
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <STEPControl_Writer.hxx>
#include <gp_Ax2.hxx>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench_block_shapes OUT.step\n");
    return 1;
  }
  const TopoDS_Shape plate = BRepPrimAPI_MakeBox(40, 40, 4).Shape();
  const TopoDS_Shape pin =
      BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(20, 20, -1), gp_Dir(0, 0, 1)), 8, 6).Shape();
  STEPControl_Writer w;
  w.Transfer(BRepAlgoAPI_Cut(plate, pin).Shape(), STEPControl_AsIs);
  return w.Write(argv[1]) == IFSelect_RetDone ? 0 : 5;
}
