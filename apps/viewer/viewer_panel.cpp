// The viewer's panel: what the render is doing, its settings, the cache and the picked record.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>

#include "viewer_app.h"
#include "viscache/util/error.h"

namespace viscache::view {

namespace {

/// A combo over `names` that sets `value` to the one chosen; true when it changed.
bool combo(const char* label, std::string& value, std::initializer_list<const char*> names) {
    bool changed = false;
    if (ImGui::BeginCombo(label, value.c_str())) {
        for (const char* n : names)
            if (ImGui::Selectable(n, value == n) && value != n) {
                value = n;
                changed = true;
            }
        ImGui::EndCombo();
    }
    return changed;
}

}  // namespace

void ViewerApp::drawPanel() {
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, ImGui::GetIO().DisplaySize.y), ImGuiCond_Always);
    ImGui::Begin("viscache", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::PushItemWidth(-120.0f);
    const ViewSettings before = m_settings;
    // What the render is doing.
    if (m_shown && m_shown->preview) {
        ImGui::Text("%s  preview (fewer samples than pixels)", m_settings.integrator.c_str());
        ImGui::Text("image: %.2f s since the last change", m_shown->seconds);
    } else if (m_shown) {
        ImGui::Text("%s  %d spp  %.2f Msamples/s", m_settings.integrator.c_str(), m_shown->passes,
                    m_shown->samplesPerSecond * 1e-6);
        ImGui::Text("image: %.2f s since the last change", m_shown->seconds);
    } else {
        ImGui::TextUnformatted("rendering the first pass");
    }
    if (const std::string status = m_worker->status(); !status.empty())
        ImGui::TextWrapped("%s", status.c_str());

    if (ImGui::CollapsingHeader("Render", ImGuiTreeNodeFlags_DefaultOpen)) {
        combo("integrator", m_settings.integrator, {"path", "cache-path", "ir"});
        if (m_settings.integrator == "cache-path") {
            ImGui::RadioButton("bounce 1", &m_settings.cacheFromBounce, 1);
            ImGui::SameLine();
            ImGui::RadioButton("bounce 2", &m_settings.cacheFromBounce, 2);
            combo("lookup", m_settings.lookup, {"snap", "snap-paper", "march", "oracle"});
            combo("cached shadow rays", m_settings.cacheShadowRays, {"unchecked", "on", "off"});
        }
        if (m_settings.integrator == "ir") {
            combo("visibility", m_settings.irVisibility, {"exact", "shadowmap", "cache"});
            ImGui::SliderInt("VPL paths", &m_settings.vpls, 1, 2000, "%d",
                             ImGuiSliderFlags_Logarithmic);
        }
        int depth = m_settings.maxDepth >= 0 ? m_settings.maxDepth : m_setup.scene.maxDepth;
        if (ImGui::InputInt("max depth", &depth)) m_settings.maxDepth = std::clamp(depth, 0, 1000);
    }
    if (ImGui::CollapsingHeader("Cache", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderFloat("alpha", &m_settings.alpha, 0.0f, 1.0f);
        // A new record count rebuilds the cache: taken when the field is left.
        ImGui::InputInt("records", &m_recordsField, 500, 2000);
        if (ImGui::IsItemDeactivatedAfterEdit())
            m_settings.records = m_recordsField = std::clamp(m_recordsField, 16, 1000000);
        ImGui::InputInt("steps/pass", &m_settings.refineSteps);
        m_settings.refineSteps = std::clamp(m_settings.refineSteps, -1, 10000);
        const CacheStatus c = m_worker->cacheStatus();
        if (c.present) {
            ImGui::Text("%u records, %.1f MB", c.records, double(c.bytes) / (1 << 20));
            ImGui::Text("step %.2f ms, %llu records moved", c.stepMs,
                        (unsigned long long)c.recordsMoved);
            if (!c.gammaVariance.empty())
                ImGui::PlotLines("var(gamma)", c.gammaVariance.data(), int(c.gammaVariance.size()),
                                 0, fmt::format("{:.4g}", c.gammaVariance.back()).c_str(), 0.0f,
                                 FLT_MAX, ImVec2(0, 60));
        } else {
            ImGui::TextUnformatted("no cache (path without an overlay)");
        }
    }
    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::SliderFloat("exposure", &m_settings.exposure, -8.0f, 8.0f, "%.1f stops"))
            m_displayDirty = true;
        int curve = int(m_settings.toneMap);
        if (ImGui::Combo("tone map", &curve, "clamp\0reinhard\0aces\0")) {
            m_settings.toneMap = ToneMap(curve);
            m_displayDirty = true;
        }
        int overlay = int(m_settings.overlay);
        if (ImGui::Combo("overlay (O)", &overlay, "off\0importance\0utility\0"))
            m_settings.overlay = Overlay(overlay);
        ImGui::SliderFloat("speed", &m_settings.speed, 1e-3f, 100.0f, "%.3g",
                           ImGuiSliderFlags_Logarithmic);
    }
    if (m_picked.valid &&
        ImGui::CollapsingHeader("Picked record", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Text("slot %u  gamma %.3f  rho %.3f", m_picked.slot, m_picked.gamma, m_picked.rho);
        ImGui::Text("utility %.3g", m_picked.utility);
        if (m_distanceMap.id)
            ImGui::Image(ImTextureID(intptr_t(m_distanceMap.id)), ImVec2(160, 160));
    }
    // Saving: numbered files named from --out-prefix.
    try {
        if (ImGui::Button("save image (P)"))
            saveImage(fmt::format("{}-{}.exr", m_options.outPrefix, ++m_saved));
        ImGui::SameLine();
        if (ImGui::Button("cache (C)"))
            saveCache(fmt::format("{}-{}.vcache", m_options.outPrefix, ++m_saved));
        ImGui::SameLine();
        if (ImGui::Button("keyframe (K)")) appendKeyframe(m_options.outPrefix + "-camera-path.txt");
    } catch (const Error& e) {
        m_message = std::string("error: ") + e.what();
    }
    if (!m_message.empty()) ImGui::TextWrapped("%s", m_message.c_str());
    ImGui::PopItemWidth();
    ImGui::End();
    if (m_settings.rendersDifferently(before) || m_settings.overlay != before.overlay)
        settingsChanged();
}

}  // namespace viscache::view
