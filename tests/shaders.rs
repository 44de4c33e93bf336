//! The 3D views' shader `src/render/scene.wgsl` must be valid WGSL and match the Rust side.
//!
//! wgpu compiles the shader only when the app starts on a GPU, where an error would be a crash on
//! a user path; naga (wgpu's own shader compiler) checks it here without a GPU. Besides validity
//! the test pins the interface the pipelines in `src/render/pipeline.rs` rely on: the entry point
//! names, the uniform block's byte layout (`Uniforms`, 96 bytes) and the vertex inputs (the
//! `vertex_attr_array!`s). Layout checks are exact: byte offsets either match or the GPU reads
//! garbage.

#![cfg(feature = "app")]

use naga::valid::{Capabilities, ValidationFlags, Validator};

const PATH: &str = "src/render/scene.wgsl";
const SOURCE: &str = include_str!("../src/render/scene.wgsl");

fn parse() -> naga::Module {
    match naga::front::wgsl::parse_str(SOURCE) {
        Ok(module) => module,
        Err(error) => panic!(
            "{PATH} does not parse:\n{}",
            error.emit_to_string_with_path(SOURCE, PATH)
        ),
    }
}

#[test]
fn scene_shader_is_valid_wgsl() {
    let module = parse();
    let mut validator = Validator::new(ValidationFlags::all(), Capabilities::default());
    if let Err(error) = validator.validate(&module) {
        panic!(
            "{PATH} is invalid:\n{}",
            error.emit_to_string_with_path(SOURCE, PATH)
        );
    }
}

#[test]
fn entry_points_used_by_the_pipelines_exist() {
    let module = parse();
    let expected = [
        ("vs_segment", naga::ShaderStage::Vertex),
        ("fs_segment_gamma", naga::ShaderStage::Fragment),
        ("fs_segment_linear", naga::ShaderStage::Fragment),
        ("vs_point", naga::ShaderStage::Vertex),
        ("fs_point_gamma", naga::ShaderStage::Fragment),
        ("fs_point_linear", naga::ShaderStage::Fragment),
    ];
    for (name, stage) in expected {
        let found = module.entry_points.iter().find(|ep| ep.name == name);
        match found {
            Some(ep) => assert_eq!(ep.stage, stage, "{name} has the wrong stage"),
            None => panic!(
                "{PATH} lacks entry point {name}; it has {:?}",
                module
                    .entry_points
                    .iter()
                    .map(|ep| &ep.name)
                    .collect::<Vec<_>>()
            ),
        }
    }
}

#[test]
fn uniform_block_matches_the_rust_struct() {
    let module = parse();
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, ty)| ty.name.as_deref() == Some("Locals"))
        .unwrap_or_else(|| panic!("{PATH} has no struct Locals"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("Locals is not a struct");
    };
    // The `#[repr(C)]` `Uniforms` in pipeline.rs: mat4 (64 B), then five 8-byte-aligned fields.
    assert_eq!(*span, 96, "Locals is {span} bytes, Uniforms is 96");
    let offsets: Vec<_> = members
        .iter()
        .map(|m| (m.name.as_deref().unwrap_or("?"), m.offset))
        .collect();
    assert_eq!(
        offsets,
        [
            ("view_proj", 0),
            ("rect_size_px", 64),
            ("ndc_scale", 72),
            ("ndc_offset", 80),
            ("pixels_per_point", 88),
            ("_padding", 92),
        ]
    );
}

/// `(location, component count)` of the vertex inputs of entry point `name`.
fn vertex_inputs(module: &naga::Module, name: &str) -> Vec<(u32, u32)> {
    let ep = module
        .entry_points
        .iter()
        .find(|ep| ep.name == name)
        .unwrap_or_else(|| panic!("no entry point {name}"));
    let mut inputs = Vec::new();
    for argument in &ep.function.arguments {
        let members = match &module.types[argument.ty].inner {
            naga::TypeInner::Struct { members, .. } => members
                .iter()
                .map(|m| (m.ty, m.binding.clone()))
                .collect::<Vec<_>>(),
            _ => vec![(argument.ty, argument.binding.clone())],
        };
        for (ty, binding) in members {
            if let Some(naga::Binding::Location { location, .. }) = binding {
                let components = match module.types[ty].inner {
                    naga::TypeInner::Scalar(_) => 1,
                    naga::TypeInner::Vector { size, .. } => size as u32,
                    ref other => panic!("{name}: unexpected input type {other:?}"),
                };
                inputs.push((location, components));
            }
        }
    }
    inputs.sort_unstable();
    inputs
}

#[test]
fn vertex_inputs_match_the_instance_layouts() {
    let module = parse();
    // SegmentInstance: p0 Float32x3, p1 Float32x3, color Unorm8x4, width Float32, caps Uint32.
    assert_eq!(
        vertex_inputs(&module, "vs_segment"),
        [(0, 3), (1, 3), (2, 4), (3, 1), (4, 1)]
    );
    // PointInstance: center Float32x3, color Unorm8x4, diameter Float32, ring width Float32.
    assert_eq!(
        vertex_inputs(&module, "vs_point"),
        [(0, 3), (1, 4), (2, 1), (3, 1)]
    );
}
