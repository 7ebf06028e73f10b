// The accelerator's RTL, package first. Used by Verilator (-f) and by the
// yosys area flow (Makefile target `area`).
rtl_model/rtl/rt_pkg.sv
rtl_model/rtl/rt_regs_pkg.sv
rtl_model/rtl/rt_delay.sv
rtl_model/rtl/rt_valid_pipe.sv
rtl_model/rtl/rt_fp_addcore.sv
rtl_model/rtl/rt_fp_add.sv
rtl_model/rtl/rt_fp_mul.sv
rtl_model/rtl/rt_fp_det2.sv
rtl_model/rtl/rt_fp_div.sv
rtl_model/rtl/rt_fp_cmp.sv
rtl_model/rtl/rt_box_unit.sv
rtl_model/rtl/rt_tri_unit.sv
rtl_model/rtl/rt_ray_setup.sv
rtl_model/rtl/rt_rr_arb.sv
rtl_model/rtl/rt_step_sched.sv
rtl_model/rtl/rt_clk_gate.sv
rtl_model/rtl/rt_pipe_gate.sv
rtl_model/rtl/rt_trav_trail.sv
rtl_model/rtl/rt_trav_stack.sv
rtl_model/rtl/rt_trav_climb.sv
rtl_model/rtl/rt_trav_slot.sv
rtl_model/rtl/rt_trav_core.sv
rtl_model/rtl/rt_trav_packet.sv
rtl_model/rtl/rt_packet_core.sv
rtl_model/rtl/rt_accel.sv
