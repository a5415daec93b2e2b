"""Input and output of runs: HDF5 run files (`hdf5`: the writer, the checkpoint and the one
resume rule), reading them back (`runfile`: frames, the stored scene, block averages of the
per-frame rheology), VTK files for ParaView (`vtk`) and the progress writer (`progress`).
Writers write what the `Simulation` hands them; they compute nothing."""
