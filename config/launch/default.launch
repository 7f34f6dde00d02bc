# The services for `deploy/run.sh --launch config/launch/default.launch` (watch them live on the bus), one per
# line: program (in build/bin) and its arguments, paths relative to the repository root. The default main job
# is the tele-operation scenario (vdt-scenario --config config/scenarios/square.yaml), which starts these itself.
aerodb-service --config config/aerodb-service.yaml
flight-dynamics --config config/flight-dynamics.yaml
recorder --config config/recorder.yaml --output-dir runs/recordings
vehicle-sim --config config/vehicle-sim.yaml
d2p-gateway --config config/d2p-gateway.yaml
