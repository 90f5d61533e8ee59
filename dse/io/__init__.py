"""The project's file formats at their edge: what is read from and written to disk.

* :mod:`.volume` -- a scene's voxels from a volume file (pyvista) or a generator;
  :mod:`.volume_header` -- a volume file's dimensions from its header alone (VTK);
* :mod:`.images` -- EXR, PNG and TIFF images and image error (OpenImageIO);
* :mod:`.atomic` -- writing a file whole or not at all (every results writer uses it);
* :mod:`.shipped` -- where the shipped models, scenes, sweeps and RTL results are (a
  checkout or an installed wheel);
* :mod:`.provenance` -- the git revision a result was made from;
* :mod:`.calibration_out` -- a calibration's result files.

Other packages read and write their own formats (config YAML in :mod:`dse.config`,
sweep and search stores, reports) and write through :mod:`.atomic`.  Importing this
package imports none of its modules, and none of them imports pyvista, VTK or
OpenImageIO before it is called.
"""
