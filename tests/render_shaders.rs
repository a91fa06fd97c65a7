//! Every WGSL file of the renderer parses and validates with naga (CPU only, no adapter), the
//! list the renderer compiles covers every file in `src/render`, and the WGSL structs have the
//! sizes of the `#[repr(C)]` Rust structs that feed them.
#![cfg(feature = "gui")]

use std::collections::BTreeSet;

use conica::render::gpu::{GpuCamera, GpuGrid, GpuStrokeStyle};
use conica::render::renderer::COMMON_WGSL;
use conica::render::{SHADERS, shader_source};

fn validate(name: &str, src: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(src)
        .unwrap_or_else(|e| panic!("{name}: WGSL parse error:\n{}", e.emit_to_string(src)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: validation error:\n{}", e.emit_to_string(src)));
    module
}

fn struct_size(module: &naga::Module, name: &str) -> u32 {
    module
        .types
        .iter()
        .find_map(|(_, ty)| match (&ty.name, &ty.inner) {
            (Some(n), naga::TypeInner::Struct { span, .. }) if n == name => Some(*span),
            _ => None,
        })
        .unwrap_or_else(|| panic!("struct {name} not found"))
}

#[test]
fn every_wgsl_file_validates_and_is_compiled() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/render");
    let on_disk: BTreeSet<String> = std::fs::read_dir(&dir)
        .expect("src/render exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    let mut compiled: BTreeSet<String> = SHADERS.iter().map(|(n, _)| n.to_string()).collect();
    compiled.insert("common.wgsl".into());
    assert_eq!(on_disk, compiled, "every WGSL file must be in SHADERS (or be the prelude)");
    validate("common.wgsl", COMMON_WGSL);
    for (name, body) in SHADERS {
        // The embedded text is the file on disk.
        let disk = std::fs::read_to_string(dir.join(name)).expect("readable");
        assert_eq!(disk, body, "{name}");
        let module = validate(name, &shader_source(body));
        let entry: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert!(entry.contains(&"vs_main") && entry.contains(&"fs_main"), "{name}: {entry:?}");
    }
}

#[test]
fn wgsl_struct_layouts_match_the_rust_structs() {
    let common = validate("common.wgsl", COMMON_WGSL);
    assert_eq!(struct_size(&common, "Camera") as usize, std::mem::size_of::<GpuCamera>());
    let grid = validate("grid.wgsl", &shader_source(SHADERS[3].1));
    assert_eq!(struct_size(&grid, "Grid") as usize, std::mem::size_of::<GpuGrid>());
    let stroke = validate("stroke.wgsl", &shader_source(SHADERS[0].1));
    assert_eq!(struct_size(&stroke, "StrokeStyle") as usize, std::mem::size_of::<GpuStrokeStyle>());
}

#[test]
fn a_broken_shader_is_rejected() {
    // The check can fail: an undefined identifier must not validate.
    let src = shader_source("fn f() -> f32 { return undefined_name; }");
    assert!(naga::front::wgsl::parse_str(&src).is_err());
}
