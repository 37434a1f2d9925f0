//! The FFRF flexible body (seed eq. 3) and the rigid body: mass matrix, quadratic velocity
//! vector, elastic and thermal-stress forces, the reduced heat equation, loads at interface
//! master nodes. One evaluation costs O(n²) in the reduced coordinates and nothing per FE node.
