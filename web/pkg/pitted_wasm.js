let wasm_bindgen = (function(exports) {
    let script_src;
    if (typeof document !== 'undefined' && document.currentScript !== null) {
        script_src = new URL(document.currentScript.src, location.href).toString();
    }

    /**
     * A reflectance model: the pitted surface (exact BRDF) or one of the references.
     */
    class Model {
        static __wrap(ptr) {
            const obj = Object.create(Model.prototype);
            obj.__wbg_ptr = ptr;
            ModelFinalization.register(obj, obj.__wbg_ptr, obj);
            return obj;
        }
        __destroy_into_raw() {
            const ptr = this.__wbg_ptr;
            this.__wbg_ptr = 0;
            ModelFinalization.unregister(this);
            return ptr;
        }
        free() {
            const ptr = this.__destroy_into_raw();
            wasm.__wbg_model_free(ptr, 0);
        }
        /**
         * Directional albedo: the closed form `Surface::directional_albedo` for the pitted surface,
         * ρ for Lambert, NaN for Oren–Nayar (no closed form).
         * @returns {number}
         */
        directional_albedo() {
            const ret = wasm.model_directional_albedo(this.__wbg_ptr);
            return ret;
        }
        /**
         * `[brdf, single, multiple]` in sr⁻¹ for source (θi, φi) and viewer (θo, φo), degrees.
         * @param {number} theta_i
         * @param {number} phi_i
         * @param {number} theta_o
         * @param {number} phi_o
         * @returns {Float64Array}
         */
        eval(theta_i, phi_i, theta_o, phi_o) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_eval(retptr, this.__wbg_ptr, theta_i, phi_i, theta_o, phi_o);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                var r3 = getDataViewMemory0().getInt32(retptr + 4 * 3, true);
                if (r3) {
                    throw takeObject(r2);
                }
                var v1 = getArrayF64FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 8, 8);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * The BRDF on the polar grid `sin θo = j/(n_r − 1)`, `Δφ = 180° k/(n_phi − 1)`, row-major.
         * @param {number} theta_i
         * @param {number} n_r
         * @param {number} n_phi
         * @returns {Float64Array}
         */
        hemisphere(theta_i, n_r, n_phi) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_hemisphere(retptr, this.__wbg_ptr, theta_i, n_r, n_phi);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var v1 = getArrayF64FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 8, 8);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * Lambert, ρ/π.
         * @param {number} albedo
         * @returns {Model}
         */
        static lambert(albedo) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_lambert(retptr, albedo);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                if (r2) {
                    throw takeObject(r1);
                }
                return Model.__wrap(r0);
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * The direction-free multiply scattered part of the BRDF (pitted surface), sr⁻¹.
         * @returns {number}
         */
        multiple() {
            const ret = wasm.model_multiple(this.__wbg_ptr);
            return ret;
        }
        /**
         * The model's name (`exact`, `oren-nayar`, `lambert`).
         * @returns {string}
         */
        name() {
            let deferred1_0;
            let deferred1_1;
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_name(retptr, this.__wbg_ptr);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                deferred1_0 = r0;
                deferred1_1 = r1;
                return getStringFromWasm0(r0, r1);
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
                wasm.__wbindgen_export(deferred1_0, deferred1_1, 1);
            }
        }
        /**
         * The full Oren–Nayar model (MATH.md §6) with roughness σ in degrees.
         * @param {number} albedo
         * @param {number} sigma_deg
         * @returns {Model}
         */
        static oren_nayar(albedo, sigma_deg) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_oren_nayar(retptr, albedo, sigma_deg);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                if (r2) {
                    throw takeObject(r1);
                }
                return Model.__wrap(r0);
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * A pitted surface: micro-scale albedo ρ ∈ [0, 1], aperture Ψ ∈ (0, 90] degrees, coverage
         * ∈ [0, 1] (the exact BRDF, MATH.md §2–4).
         * @param {number} albedo
         * @param {number} aperture_deg
         * @param {number} coverage
         * @returns {Model}
         */
        static pitted(albedo, aperture_deg, coverage) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_pitted(retptr, albedo, aperture_deg, coverage);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                if (r2) {
                    throw takeObject(r1);
                }
                return Model.__wrap(r0);
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * A pitted surface with glossy walls (MATH.md §8): as [`Model::pitted`] plus the specular
         * weight s ∈ [0, 1], GGX roughness α ∈ [0, 1] and index η ∈ (1, 3]. s = 0 is
         * [`Model::pitted`]. `fast`: the fixed cubature the fits use (~3e-4 relative in the lobe's
         * single scattering) and the patterned closure's word L→L→e, for the curves and maps; else
         * the core's default (tolerance 1e-10 and the two-lobe closure, ~14 ms natively with its
         * L→L→L from rays, whose first evaluation builds the three-bounce patterns, ~50 ms; the
         * read-outs). The
         * directional albedo and the multiple part are NaN (no closed form, the latter depends on
         * the directions).
         * @param {number} albedo
         * @param {number} aperture_deg
         * @param {number} coverage
         * @param {number} specular
         * @param {number} roughness
         * @param {number} ior
         * @param {boolean} fast
         * @returns {Model}
         */
        static pitted_glossy(albedo, aperture_deg, coverage, specular, roughness, ior, fast) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_pitted_glossy(retptr, albedo, aperture_deg, coverage, specular, roughness, ior, fast);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                if (r2) {
                    throw takeObject(r1);
                }
                return Model.__wrap(r0);
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * The BRDF in the meridional plane at `azimuth` degrees from the plane of incidence, at `n`
         * signed view co-elevations from −90° to 90° (positive on the `azimuth` side: backward in the
         * plane of incidence). NaN where the model is not finite.
         * @param {number} theta_i
         * @param {number} phi_i
         * @param {number} azimuth
         * @param {number} n
         * @returns {Float64Array}
         */
        plane(theta_i, phi_i, azimuth, n) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_plane(retptr, this.__wbg_ptr, theta_i, phi_i, azimuth, n);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var v1 = getArrayF64FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 8, 8);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * A sphere of this material, `size × size` RGBA, viewed orthographically, lit from (θ, φ)
         * degrees about the viewing direction (φ = 0: from the right); radiance × `scale`, sRGB.
         * The BRDF is evaluated exactly on a `grid × grid` lattice and interpolated between.
         * @param {number} size
         * @param {number} theta_l
         * @param {number} phi_l
         * @param {number} scale
         * @param {number} grid
         * @returns {Uint8Array}
         */
        sphere(size, theta_l, phi_l, scale, grid) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.model_sphere(retptr, this.__wbg_ptr, size, theta_l, phi_l, scale, grid);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var v1 = getArrayU8FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 1, 1);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
    }
    if (Symbol.dispose) Model.prototype[Symbol.dispose] = Model.prototype.free;
    exports.Model = Model;

    /**
     * The texton of one pit for a source and a viewer (MATH.md §5, paper fig. 13) with its
     * area-weighted radiance histogram (fig. 14), rendered by the core's `pitted::imaging` (view
     * projection: the viewer's side of the pit at the bottom of the image).
     */
    class Texton {
        static __wrap(ptr) {
            const obj = Object.create(Texton.prototype);
            obj.__wbg_ptr = ptr;
            TextonFinalization.register(obj, obj.__wbg_ptr, obj);
            return obj;
        }
        __destroy_into_raw() {
            const ptr = this.__wbg_ptr;
            this.__wbg_ptr = 0;
            TextonFinalization.unregister(this);
            return ptr;
        }
        free() {
            const ptr = this.__destroy_into_raw();
            wasm.__wbg_texton_free(ptr, 0);
        }
        /**
         * As the constructor, with glossy walls (MATH.md §8): specular weight s ∈ [0, 1], GGX
         * roughness α ∈ (0, 1] (0 only with s = 0) and index η ∈ (1, 3]; the interreflection of
         * the lobes is path traced with `paths` paths per sample (fixed seeds;
         * `pitted::imaging::glossy`).
         * @param {number} albedo
         * @param {number} aperture_deg
         * @param {number} theta_i
         * @param {number} phi_i
         * @param {number} theta_o
         * @param {number} phi_o
         * @param {number} size
         * @param {number} samples
         * @param {number} margin
         * @param {number} specular
         * @param {number} roughness
         * @param {number} ior
         * @param {number} paths
         * @returns {Texton}
         */
        static glossy(albedo, aperture_deg, theta_i, phi_i, theta_o, phi_o, size, samples, margin, specular, roughness, ior, paths) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.texton_glossy(retptr, albedo, aperture_deg, theta_i, phi_i, theta_o, phi_o, size, samples, margin, specular, roughness, ior, paths);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                if (r2) {
                    throw takeObject(r1);
                }
                return Texton.__wrap(r0);
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * Area-weighted radiance histogram of the pit (plane excluded), `bins` bins over `[0, hi]`,
         * as fractions of the orifice's projected area (samples above `hi` are counted in the total
         * but in no bin).
         * @param {number} bins
         * @param {number} hi
         * @returns {Float64Array}
         */
        histogram(bins, hi) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.texton_histogram(retptr, this.__wbg_ptr, bins, hi);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                var r3 = getDataViewMemory0().getInt32(retptr + 4 * 3, true);
                if (r3) {
                    throw takeObject(r2);
                }
                var v1 = getArrayF64FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 8, 8);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * Largest sample radiance inside the orifice.
         * @returns {number}
         */
        max_cavity_radiance() {
            const ret = wasm.texton_max_cavity_radiance(this.__wbg_ptr);
            return ret;
        }
        /**
         * Largest pixel radiance.
         * @returns {number}
         */
        max_radiance() {
            const ret = wasm.texton_max_radiance(this.__wbg_ptr);
            return ret;
        }
        /**
         * Renders a `size × size` texton of a pit of albedo ρ and aperture Ψ (degrees; albedo
         * first, then geometry, as [`Model::pitted`] and the core's `Pit::new`), source
         * (θi, φi), viewer (θo < 90°, φo), degrees, with `samples` per pixel (1, 4, 9, 16, …;
         * stratified) and `margin` orifice radii of plane around the orifice.
         * @param {number} albedo
         * @param {number} aperture_deg
         * @param {number} theta_i
         * @param {number} phi_i
         * @param {number} theta_o
         * @param {number} phi_o
         * @param {number} size
         * @param {number} samples
         * @param {number} margin
         */
        constructor(albedo, aperture_deg, theta_i, phi_i, theta_o, phi_o, size, samples, margin) {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.texton_new(retptr, albedo, aperture_deg, theta_i, phi_i, theta_o, phi_o, size, samples, margin);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
                if (r2) {
                    throw takeObject(r1);
                }
                this.__wbg_ptr = r0;
                TextonFinalization.register(this, this.__wbg_ptr, this);
                return this;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * Mean radiance over the orifice: the pit's BRDF × cos θi (NaN if no sample fell inside).
         * @returns {number}
         */
        pit_mean() {
            const ret = wasm.texton_pit_mean(this.__wbg_ptr);
            return ret;
        }
        /**
         * Standard error of [`Texton::pit_mean`]'s interreflected part (0 for matte walls;
         * `undefined` where the orifice's samples traced fewer than 10/α² paths, too few to resolve
         * the walls' lobe).
         * @returns {number | undefined}
         */
        pit_mean_stderr() {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.texton_pit_mean_stderr(retptr, this.__wbg_ptr);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r2 = getDataViewMemory0().getFloat64(retptr + 8 * 1, true);
                return r0 === 0 ? undefined : r2;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * Radiance of the plane around the pit, ρ/π cos θi.
         * @returns {number}
         */
        plane_radiance() {
            const ret = wasm.texton_plane_radiance(this.__wbg_ptr);
            return ret;
        }
        /**
         * Radiance per pixel (per unit normal irradiance), row-major from the top.
         * @returns {Float32Array}
         */
        radiance() {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.texton_radiance(retptr, this.__wbg_ptr);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var v1 = getArrayF32FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 4, 4);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
        /**
         * Grey-level RGBA image, the brightest pixel white (as in the paper's fig. 13).
         * @returns {Uint8Array}
         */
        rgba() {
            try {
                const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
                wasm.texton_rgba(retptr, this.__wbg_ptr);
                var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
                var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
                var v1 = getArrayU8FromWasm0(r0, r1).slice();
                wasm.__wbindgen_export(r0, r1 * 1, 1);
                return v1;
            } finally {
                wasm.__wbindgen_add_to_stack_pointer(16);
            }
        }
    }
    if (Symbol.dispose) Texton.prototype[Symbol.dispose] = Texton.prototype.free;
    exports.Texton = Texton;

    /**
     * The colour of `t ∈ [0, 1]` on the hemisphere map's scale, `[r, g, b]`.
     * @param {number} t
     * @returns {Uint8Array}
     */
    function colormap(t) {
        try {
            const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
            wasm.colormap(retptr, t);
            var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
            var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
            var v1 = getArrayU8FromWasm0(r0, r1).slice();
            wasm.__wbindgen_export(r0, r1 * 1, 1);
            return v1;
        } finally {
            wasm.__wbindgen_add_to_stack_pointer(16);
        }
    }
    exports.colormap = colormap;

    /**
     * Colours a polar grid from [`Model::hemisphere`] into a `size × size` RGBA disc (backscatter on
     * the right), from `vmin` to `vmax`.
     * @param {Float64Array} grid
     * @param {number} n_r
     * @param {number} n_phi
     * @param {number} size
     * @param {number} vmin
     * @param {number} vmax
     * @returns {Uint8Array}
     */
    function hemisphere_rgba(grid, n_r, n_phi, size, vmin, vmax) {
        try {
            const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
            const ptr0 = passArrayF64ToWasm0(grid, wasm.__wbindgen_export2);
            const len0 = WASM_VECTOR_LEN;
            wasm.hemisphere_rgba(retptr, ptr0, len0, n_r, n_phi, size, vmin, vmax);
            var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
            var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
            var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
            var r3 = getDataViewMemory0().getInt32(retptr + 4 * 3, true);
            if (r3) {
                throw takeObject(r2);
            }
            var v2 = getArrayU8FromWasm0(r0, r1).slice();
            wasm.__wbindgen_export(r0, r1 * 1, 1);
            return v2;
        } finally {
            wasm.__wbindgen_add_to_stack_pointer(16);
        }
    }
    exports.hemisphere_rgba = hemisphere_rgba;

    /**
     * The fitting's measurement CSV (`theta_i,phi_i,theta_o,phi_o,brdf[,weight]`, degrees and
     * sr⁻¹, header optional), parsed by the core's `pitted::measured::generic` so that the page and
     * `pitted fit --data` read the same files the same way. Returns five numbers per measurement,
     * flat: θi, φi, θo, φo (degrees) and the BRDF (sr⁻¹); the weight is not returned. A malformed
     * file is a JS error with the core's message, `NAME line L, column C: ...`.
     * @param {string} text
     * @param {string} name
     * @returns {Float64Array}
     */
    function parse_fitting_csv(text, name) {
        try {
            const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
            const ptr0 = passStringToWasm0(text, wasm.__wbindgen_export2, wasm.__wbindgen_export3);
            const len0 = WASM_VECTOR_LEN;
            const ptr1 = passStringToWasm0(name, wasm.__wbindgen_export2, wasm.__wbindgen_export3);
            const len1 = WASM_VECTOR_LEN;
            wasm.parse_fitting_csv(retptr, ptr0, len0, ptr1, len1);
            var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
            var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
            var r2 = getDataViewMemory0().getInt32(retptr + 4 * 2, true);
            var r3 = getDataViewMemory0().getInt32(retptr + 4 * 3, true);
            if (r3) {
                throw takeObject(r2);
            }
            var v3 = getArrayF64FromWasm0(r0, r1).slice();
            wasm.__wbindgen_export(r0, r1 * 8, 8);
            return v3;
        } finally {
            wasm.__wbindgen_add_to_stack_pointer(16);
        }
    }
    exports.parse_fitting_csv = parse_fitting_csv;

    /**
     * The crate version.
     * @returns {string}
     */
    function version() {
        let deferred1_0;
        let deferred1_1;
        try {
            const retptr = wasm.__wbindgen_add_to_stack_pointer(-16);
            wasm.version(retptr);
            var r0 = getDataViewMemory0().getInt32(retptr + 4 * 0, true);
            var r1 = getDataViewMemory0().getInt32(retptr + 4 * 1, true);
            deferred1_0 = r0;
            deferred1_1 = r1;
            return getStringFromWasm0(r0, r1);
        } finally {
            wasm.__wbindgen_add_to_stack_pointer(16);
            wasm.__wbindgen_export(deferred1_0, deferred1_1, 1);
        }
    }
    exports.version = version;
    function __wbg_get_imports() {
        const import0 = {
            __proto__: null,
            __wbg_Error_30c8987f7c2ed4e2: function(arg0, arg1) {
                const ret = Error(getStringFromWasm0(arg0, arg1));
                return addHeapObject(ret);
            },
            __wbg___wbindgen_throw_41e9ee4f547fc59a: function(arg0, arg1) {
                throw new Error(getStringFromWasm0(arg0, arg1));
            },
        };
        return {
            __proto__: null,
            "./pitted_wasm_bg.js": import0,
        };
    }

    const ModelFinalization = (typeof FinalizationRegistry === 'undefined')
        ? { register: () => {}, unregister: () => {} }
        : new FinalizationRegistry(ptr => wasm.__wbg_model_free(ptr, 1));
    const TextonFinalization = (typeof FinalizationRegistry === 'undefined')
        ? { register: () => {}, unregister: () => {} }
        : new FinalizationRegistry(ptr => wasm.__wbg_texton_free(ptr, 1));

    function addHeapObject(obj) {
        if (heap_next === heap.length) heap.push(heap.length + 1);
        const idx = heap_next;
        heap_next = heap[idx];

        heap[idx] = obj;
        return idx;
    }

    function dropObject(idx) {
        if (idx < 1028) return;
        heap[idx] = heap_next;
        heap_next = idx;
    }

    function getArrayF32FromWasm0(ptr, len) {
        ptr = ptr >>> 0;
        return getFloat32ArrayMemory0().subarray(ptr / 4, ptr / 4 + len);
    }

    function getArrayF64FromWasm0(ptr, len) {
        ptr = ptr >>> 0;
        return getFloat64ArrayMemory0().subarray(ptr / 8, ptr / 8 + len);
    }

    function getArrayU8FromWasm0(ptr, len) {
        ptr = ptr >>> 0;
        return getUint8ArrayMemory0().subarray(ptr / 1, ptr / 1 + len);
    }

    let cachedDataViewMemory0 = null;
    function getDataViewMemory0() {
        if (cachedDataViewMemory0 === null || cachedDataViewMemory0.buffer.detached === true || (cachedDataViewMemory0.buffer.detached === undefined && cachedDataViewMemory0.buffer !== wasm.memory.buffer)) {
            cachedDataViewMemory0 = new DataView(wasm.memory.buffer);
        }
        return cachedDataViewMemory0;
    }

    let cachedFloat32ArrayMemory0 = null;
    function getFloat32ArrayMemory0() {
        if (cachedFloat32ArrayMemory0 === null || cachedFloat32ArrayMemory0.byteLength === 0) {
            cachedFloat32ArrayMemory0 = new Float32Array(wasm.memory.buffer);
        }
        return cachedFloat32ArrayMemory0;
    }

    let cachedFloat64ArrayMemory0 = null;
    function getFloat64ArrayMemory0() {
        if (cachedFloat64ArrayMemory0 === null || cachedFloat64ArrayMemory0.byteLength === 0) {
            cachedFloat64ArrayMemory0 = new Float64Array(wasm.memory.buffer);
        }
        return cachedFloat64ArrayMemory0;
    }

    function getStringFromWasm0(ptr, len) {
        return decodeText(ptr >>> 0, len);
    }

    let cachedUint8ArrayMemory0 = null;
    function getUint8ArrayMemory0() {
        if (cachedUint8ArrayMemory0 === null || cachedUint8ArrayMemory0.byteLength === 0) {
            cachedUint8ArrayMemory0 = new Uint8Array(wasm.memory.buffer);
        }
        return cachedUint8ArrayMemory0;
    }

    function getObject(idx) { return heap[idx]; }

    let heap = new Array(1024).fill(undefined);
    heap.push(undefined, null, true, false);

    let heap_next = heap.length;

    function passArrayF64ToWasm0(arg, malloc) {
        const ptr = malloc(arg.length * 8, 8) >>> 0;
        getFloat64ArrayMemory0().set(arg, ptr / 8);
        WASM_VECTOR_LEN = arg.length;
        return ptr;
    }

    function passStringToWasm0(arg, malloc, realloc) {
        if (realloc === undefined) {
            const buf = cachedTextEncoder.encode(arg);
            const ptr = malloc(buf.length, 1) >>> 0;
            getUint8ArrayMemory0().subarray(ptr, ptr + buf.length).set(buf);
            WASM_VECTOR_LEN = buf.length;
            return ptr;
        }

        let len = arg.length;
        let ptr = malloc(len, 1) >>> 0;

        const mem = getUint8ArrayMemory0();

        let offset = 0;

        for (; offset < len; offset++) {
            const code = arg.charCodeAt(offset);
            if (code > 0x7F) break;
            mem[ptr + offset] = code;
        }
        if (offset !== len) {
            if (offset !== 0) {
                arg = arg.slice(offset);
            }
            ptr = realloc(ptr, len, len = offset + arg.length * 3, 1) >>> 0;
            const view = getUint8ArrayMemory0().subarray(ptr + offset, ptr + len);
            const ret = cachedTextEncoder.encodeInto(arg, view);

            offset += ret.written;
            ptr = realloc(ptr, len, offset, 1) >>> 0;
        }

        WASM_VECTOR_LEN = offset;
        return ptr;
    }

    function takeObject(idx) {
        const ret = getObject(idx);
        dropObject(idx);
        return ret;
    }

    let cachedTextDecoder = new TextDecoder('utf-8', { ignoreBOM: true, fatal: true });
    cachedTextDecoder.decode();
    function decodeText(ptr, len) {
        return cachedTextDecoder.decode(getUint8ArrayMemory0().subarray(ptr, ptr + len));
    }

    const cachedTextEncoder = new TextEncoder();

    if (!('encodeInto' in cachedTextEncoder)) {
        cachedTextEncoder.encodeInto = function (arg, view) {
            const buf = cachedTextEncoder.encode(arg);
            view.set(buf);
            return {
                read: arg.length,
                written: buf.length
            };
        };
    }

    let WASM_VECTOR_LEN = 0;

    let wasmModule, wasmInstance, wasm;
    function __wbg_finalize_init(instance, module) {
        wasmInstance = instance;
        wasm = instance.exports;
        wasmModule = module;
        cachedDataViewMemory0 = null;
        cachedFloat32ArrayMemory0 = null;
        cachedFloat64ArrayMemory0 = null;
        cachedUint8ArrayMemory0 = null;
        return wasm;
    }

    async function __wbg_load(module, imports) {
        if (typeof Response === 'function' && module instanceof Response) {
            if (!module.ok) {
                throw new Error(`failed to fetch Wasm: ${module.status} ${module.statusText} fetching '${module.url}'`);
            }

            if (typeof WebAssembly.instantiateStreaming === 'function') {
                try {
                    return await WebAssembly.instantiateStreaming(module, imports);
                } catch (e) {
                    const validResponse = expectedResponseType(module.type);

                    if (validResponse && module.headers.get('Content-Type') !== 'application/wasm') {
                        console.warn("`WebAssembly.instantiateStreaming` failed because your server does not serve Wasm with `application/wasm` MIME type. Falling back to `WebAssembly.instantiate` which is slower. Original error:\n", e);

                    } else { throw e; }
                }
            }

            const bytes = await module.arrayBuffer();
            return await WebAssembly.instantiate(bytes, imports);
        } else {
            const instance = await WebAssembly.instantiate(module, imports);

            if (instance instanceof WebAssembly.Instance) {
                return { instance, module };
            } else {
                return instance;
            }
        }

        function expectedResponseType(type) {
            switch (type) {
                case 'basic': case 'cors': case 'default': return true;
            }
            return false;
        }
    }

    function initSync(module) {
        if (wasm !== undefined) return wasm;


        if (module !== undefined) {
            if (Object.getPrototypeOf(module) === Object.prototype) {
                ({module} = module)
            } else {
                console.warn('using deprecated parameters for `initSync()`; pass a single object instead')
            }
        }

        const imports = __wbg_get_imports();
        if (!(module instanceof WebAssembly.Module)) {
            module = new WebAssembly.Module(module);
        }
        const instance = new WebAssembly.Instance(module, imports);
        return __wbg_finalize_init(instance, module);
    }

    async function __wbg_init(module_or_path) {
        if (wasm !== undefined) return wasm;


        if (module_or_path !== undefined) {
            if (Object.getPrototypeOf(module_or_path) === Object.prototype) {
                ({module_or_path} = module_or_path)
            } else {
                console.warn('using deprecated parameters for the initialization function; pass a single object instead')
            }
        }

        if (module_or_path === undefined && script_src !== undefined) {
            module_or_path = script_src.replace(/\.js$/, "_bg.wasm");
        }
        const imports = __wbg_get_imports();

        if (typeof module_or_path === 'string' || (typeof Request === 'function' && module_or_path instanceof Request) || (typeof URL === 'function' && module_or_path instanceof URL)) {
            module_or_path = fetch(module_or_path);
        }

        const { instance, module } = await __wbg_load(await module_or_path, imports);

        return __wbg_finalize_init(instance, module);
    }

    return Object.assign(__wbg_init, { initSync }, exports);
})({ __proto__: null });
