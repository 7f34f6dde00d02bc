# The services for `deploy/run.sh --console`: the whole tele-operation with the renderer and the operator console,
# flown from a browser at http://127.0.0.1:8080/ (docs/VR_CONSOLE.md). One per line: program (in build/bin) and
# its arguments, paths relative to the repository root.
aerodb-service --config config/aerodb-service.yaml
flight-dynamics --config config/flight-dynamics.yaml
recorder --config config/recorder.yaml --output-dir runs/recordings
vehicle-sim --config config/vehicle-sim.yaml
d2p-gateway --config config/d2p-gateway.yaml
vr-renderer --config config/vr-renderer.yaml
console --config config/console.yaml
