//! Geometry kernel (work in progress).
#![no_std]
