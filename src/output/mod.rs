//! Output writers: CSV time histories, VTK (VTU + PVD) series, PNG/SVG plots, temperature
//! contours.
