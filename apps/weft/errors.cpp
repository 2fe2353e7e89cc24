#include "errors.hpp"

#include <iostream>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::app {

int guarded(const std::string& scene, const std::function<int()>& body) {
  auto located = [&](const std::string& what) {
    return what.rfind(scene, 0) == 0 || what.empty() || what[0] != '/' ? what : scene + ": " + what;
  };
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "weft: error: " << located(e.what()) << "\n";
    return int(ExitCode::kBadInput);
  } catch (const IoError& e) {
    std::cerr << "weft: error: " << located(e.what()) << "\n";
    return int(ExitCode::kIoError);
  } catch (const SimulationError& e) {
    std::cerr << "weft: error: simulation failed at frame " << e.frame() << ", t = " << e.time() << " s, stage '"
              << e.stage() << "': " << e.what() << "\n";
    return int(ExitCode::kSimulationFailed);
  } catch (const InternalError& e) {
    std::cerr << "weft: internal error (a bug, please report it): " << e.what() << "\n";
    return int(ExitCode::kSimulationFailed);
  } catch (const std::exception& e) {
    std::cerr << "weft: error: " << e.what() << "\n";
    return int(ExitCode::kSimulationFailed);
  }
}

}  // namespace weft::app
