//! `warpscope list`: distributions, samplers, integrands, scenes and generated WGSL.

use crate::sampling::Sampler;
use crate::scene::{BUILTIN_SCENES, Scene};
use crate::warp::{Function, distribution_specs};

pub(super) fn list() {
    println!("distributions (warpscope sample NAME --param name=value):");
    for (name, about, params) in distribution_specs() {
        println!("  {name:<18} {about}");
        for p in params {
            println!("      {:<11} default {:<14} {}", p.name, p.default, p.range);
        }
    }
    println!("\nfunctions for `tabulated` (--param function=NAME):");
    for f in Function::ALL {
        println!("  {:<18} {}", f.name(), f.formula());
    }
    println!("\nintegrands (warpscope integrate --integrand NAME), with exact values:");
    for (name, formula, value) in crate::integrate::integrand_table() {
        println!("  {name:<18} {value:<20.15} {formula}");
    }
    println!(
        "  {:<18} {:<20} your own f: --expr 'fn f(x: f32) -> f32 {{ ... }}' --range A,B [--exact V]",
        "typed", "stated or quadrature"
    );
    println!("\nsamplers (--sampler NAME):");
    for s in Sampler::ALL {
        println!("  {:<18} {}", s.name(), s.description());
    }
    println!("\nscenes (warpscope render NAME --out FILE.png; files in assets/scenes/):");
    for (name, _) in BUILTIN_SCENES {
        match Scene::builtin(name) {
            Ok(scene) => println!("  {name:<18} {}", scene.title),
            Err(e) => println!("  {name:<18} (invalid: {e})"),
        }
    }
}
