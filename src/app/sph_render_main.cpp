// sph-render: advance a scene, write diagnostics.csv, run.json, particle dumps and (with
// the renderer) PNG frames and a video. The command is sph::app::sph_render (sph_app).
#include "app/sph_render.hpp"
#include "app/wait_policy.hpp"

int main(int argc, char** argv) {
  sph::app::restart_with_short_spin(argv);
  return sph::app::sph_render(argc, argv);
}
